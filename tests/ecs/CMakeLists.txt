# herd::ecs tests. HERD_ECS_ENABLE_ASSERTS turns the contract checks on in every build type (the
# whole executable, so every translation unit sees the same inline code), which lets
# assert_test.cpp check them in Release and in the sanitizer build too.

# One translation unit per public header that includes only that header (twice, for the
# include guard): a header that forgets an include fails to compile here.
file(GLOB herd_ecs_headers CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/ecs/include/herd/ecs/*.hpp)
set(herd_ecs_header_sources)
foreach(header ${herd_ecs_headers})
  get_filename_component(name ${header} NAME_WE)
  set(source ${CMAKE_CURRENT_BINARY_DIR}/header_${name}.cpp)
  file(CONFIGURE OUTPUT ${source} CONTENT
    "// Generated: includes only herd/ecs/${name}.hpp.\n#include <herd/ecs/${name}.hpp>\n#include <herd/ecs/${name}.hpp>\n")
  list(APPEND herd_ecs_header_sources ${source})
endforeach()

herd_test_executable(herd_ecs_tests
  SOURCES
    assert_test.cpp
    concept_test.cpp
    context_test.cpp
    entity_test.cpp
    odr_test.cpp
    registry_test.cpp
    sparse_set_test.cpp
    storage_test.cpp
    type_index_test.cpp
    view_test.cpp
    ${herd_ecs_header_sources}
  LIBS herd::ecs
  TIMEOUT 60)
target_compile_definitions(herd_ecs_tests PRIVATE HERD_ECS_ENABLE_ASSERTS)
