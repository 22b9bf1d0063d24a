# herd::systems tests, one file per source, plus a test that includes every public header.
herd_test_executable(herd_systems_tests
  SOURCES
    random_test.cpp
    parameter_test.cpp
    recipe_test.cpp
    horse_roll_test.cpp
    movement_system_test.cpp recycle_system_test.cpp skin_system_test.cpp animation_system_test.cpp simulation_test.cpp embedding_test.cpp
    odr_test.cpp
    variation_system_test.cpp render_system_test.cpp coat_compression_test.cpp
    lod_job_test.cpp
    coat_classes_test.cpp
  LIBS herd::systems
)
target_compile_definitions(herd_systems_tests PRIVATE HERD_RECIPES_DIR="${PROJECT_SOURCE_DIR}/systems/recipes")
if(HERD_FOX_MODEL)
  target_compile_definitions(herd_systems_tests PRIVATE HERD_FOX_MODEL="${HERD_FOX_MODEL}")
endif()
