# cmake -DSHADER_DIR=dir -DOUTPUT=file.cpp -P embed_shaders.cmake
# Writes a C++ source holding every SHADER_DIR/*.glsl as a char array, plus the lookup table
# that herd::render::embedded_shader() searches (sorted by file name).
if(NOT SHADER_DIR OR NOT OUTPUT)
  message(FATAL_ERROR "embed_shaders.cmake: SHADER_DIR and OUTPUT are required")
endif()
file(GLOB inputs ${SHADER_DIR}/*.glsl)
list(SORT inputs)

set(body "// Generated from render/shaders/*.glsl by embed_shaders.cmake; do not edit.\n")
string(APPEND body "#include <cstddef>\n#include <string_view>\n\n#include \"shader_table.hpp\"\n\n")
string(APPEND body "namespace herd::render::detail {\nnamespace {\n")
set(table "")
set(count 0)
foreach(input IN LISTS inputs)
  get_filename_component(name ${input} NAME)
  file(READ ${input} hex HEX)
  string(LENGTH "${hex}" hex_length)
  math(EXPR size "${hex_length} / 2")
  # Two hex digits per byte → "0x..," with a line break every 16 bytes.
  string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," bytes "${hex}")
  string(REGEX REPLACE "((0x[0-9a-f][0-9a-f],){16})" "\\1\n" bytes "${bytes}")
  string(APPEND body "// ${name}\nconst unsigned char shader_${count}[] = {\n${bytes}0x00};\n")
  string(APPEND table "    {\"${name}\", std::string_view(reinterpret_cast<const char*>(shader_${count}), ${size})},\n")
  math(EXPR count "${count} + 1")
endforeach()
string(APPEND body "}  // namespace\n\n")
if(count EQUAL 0)
  string(APPEND body "const EmbeddedShader* embedded_shaders() { return nullptr; }\n")
else()
  string(APPEND body "const EmbeddedShader* embedded_shaders() {\n  // Function-local: built on first use, after the arrays it points into.
  static const EmbeddedShader table[] = {\n${table}  };\n  return table;\n}\n")
endif()
string(APPEND body "std::size_t embedded_shader_count() { return ${count}; }\n\n}  // namespace herd::render::detail\n")

file(WRITE ${OUTPUT} "${body}")
