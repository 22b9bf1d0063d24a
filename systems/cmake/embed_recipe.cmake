# cmake -DINPUT=recipe.json -DOUTPUT=file.cpp -P embed_recipe.cmake
# Writes a C++ source defining herd::systems::builtin_recipe_json() over INPUT's bytes.
if(NOT INPUT OR NOT OUTPUT)
  message(FATAL_ERROR "embed_recipe.cmake: INPUT and OUTPUT are required")
endif()
file(READ ${INPUT} hex HEX)
string(LENGTH "${hex}" hex_length)
math(EXPR size "${hex_length} / 2")
# Two hex digits per byte → "0x..," with a line break every 16 bytes.
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," bytes "${hex}")
string(REGEX REPLACE "((0x[0-9a-f][0-9a-f],){16})" "\\1\n" bytes "${bytes}")
get_filename_component(name ${INPUT} NAME)
file(WRITE ${OUTPUT} "// Generated from systems/recipes/${name} by embed_recipe.cmake; do not edit.
#include <string_view>

#include \"herd/systems/recipe.hpp\"

namespace herd::systems {
namespace {
const unsigned char recipe_bytes[] = {
${bytes}0x00};
}  // namespace

std::string_view builtin_recipe_json() {
  return std::string_view(reinterpret_cast<const char*>(recipe_bytes), ${size});
}

}  // namespace herd::systems
")
