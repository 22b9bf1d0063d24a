# libFuzzer targets (-DHERD_FUZZ=ON with clang; the README's "Fuzzing" says how to run them).
# Everything in the build is compiled with -fsanitize=fuzzer-no-link,address,undefined and with
# assertions on (see the top-level CMakeLists.txt); each target adds libFuzzer's main.
function(herd_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(herd_fuzz_${name} ${name}_fuzz.cpp)
  target_link_libraries(herd_fuzz_${name} PRIVATE ${ARG_LIBS})
  target_link_options(herd_fuzz_${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(herd_fuzz herd_fuzz_${name})
endfunction()

add_custom_target(herd_fuzz)
herd_fuzz_target(gltf LIBS herd::anim)
herd_fuzz_target(recipe LIBS herd::systems)
herd_fuzz_target(cli LIBS herd_cli)
herd_fuzz_target(studio LIBS herd_studio)

# Writes the seed corpora (tests/fuzz/corpus) from herd's own output; not part of a fuzz run.
add_executable(herd_fuzz_make_seeds make_seeds.cpp)
target_link_libraries(herd_fuzz_make_seeds PRIVATE herd::anim herd::systems herd_cli)
