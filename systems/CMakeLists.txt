# herd::systems — randomised parameters, variation recipes (and, with issue 5 §4, the systems).
# Depends on herd::ecs, herd::anim and herd::render.
find_package(nlohmann_json REQUIRED)
herd_config_dependency(nlohmann_json)

herd_module(systems)
target_sources(herd_systems PRIVATE
  src/random.cpp
  src/parameter.cpp
  src/recipe.cpp
  src/horse_roll.cpp
  src/horse_roller.cpp
  src/movement_system.cpp src/recycle_system.cpp src/skin_system.cpp src/animation_system.cpp src/simulation.cpp
  src/variation_system.cpp src/render_system.cpp
  src/lod_job.cpp src/coat_classes.cpp
)
target_link_libraries(herd_systems PUBLIC herd::ecs herd::anim herd::render nlohmann_json::nlohmann_json)

# The built-in recipe: recipes/parade.json embedded as a char array, so the binary needs no file
# at run time (the same file is the example users copy and pass with --recipe).
set(herd_systems_recipe ${CMAKE_CURRENT_SOURCE_DIR}/recipes/parade.json)
set(herd_systems_embedded ${CMAKE_CURRENT_BINARY_DIR}/embedded_recipe.cpp)
add_custom_command(
  OUTPUT ${herd_systems_embedded}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${herd_systems_recipe} -DOUTPUT=${herd_systems_embedded}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_recipe.cmake
  DEPENDS ${herd_systems_recipe} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_recipe.cmake
  COMMENT "Embedding the built-in recipe"
  VERBATIM)
target_sources(herd_systems PRIVATE ${herd_systems_embedded})
install(FILES ${herd_systems_recipe} recipes/README.md DESTINATION ${CMAKE_INSTALL_DATADIR}/herd/recipes)
