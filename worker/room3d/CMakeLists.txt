# The room3d module (room3d_module.h): the renderer (OSMesa, and with it LLVM), the image
# code (OpenCV) and the room3d instantiation of the job runner and render, loaded with
# dlopen on the first room3d job so that no other dpw-worker start pays for them. It holds
# its own copies of the static libraries below, hidden (only its extern "C" entry points
# are exported), so it needs them compiled as PIC.
set(DPW_ROOM3D_MODULE_LIBS dpw_checkpoint dpw_room3d dpw_envs dpw_learner dpw_common)
foreach(lib IN LISTS DPW_ROOM3D_MODULE_LIBS)
  set_property(TARGET ${lib} PROPERTY POSITION_INDEPENDENT_CODE ON)
  # Static libraries are never interposed: let the compiler inline across them as in PIE.
  target_compile_options(${lib} PRIVATE -fno-semantic-interposition)
endforeach()
add_library(dpw_room3d_runner MODULE room3d_module.cc room3d_render.cc)
target_link_libraries(dpw_room3d_runner PRIVATE ${DPW_ROOM3D_MODULE_LIBS})
set_target_properties(dpw_room3d_runner PROPERTIES CXX_VISIBILITY_PRESET hidden
                                                   VISIBILITY_INLINES_HIDDEN ON)
target_link_options(dpw_room3d_runner PRIVATE -Wl,--exclude-libs,ALL)
# Installed beside the executables' bin/ (bin/../lib), where room3d_module_loader looks.
install(TARGETS dpw_room3d_runner LIBRARY DESTINATION lib)

# Whatever links dpw_worker can run room3d jobs: build the module with it.
add_dependencies(dpw_worker dpw_room3d_runner)
target_compile_definitions(dpw_worker PRIVATE
  DPW_ROOM3D_MODULE_PATH="$<TARGET_FILE:dpw_room3d_runner>")
