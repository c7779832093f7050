add_subdirectory(symmetric_top)
add_subdirectory(screw_plugin)
add_subdirectory(drag_plugin)
add_subdirectory(arm)
