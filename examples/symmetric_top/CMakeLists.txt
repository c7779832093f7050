add_executable(orthodyn-symmetric-top symmetric_top.cc)
target_link_libraries(orthodyn-symmetric-top PRIVATE orthodyn::orthodyn)
orthodyn_set_warnings(orthodyn-symmetric-top)
install(TARGETS orthodyn-symmetric-top RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
