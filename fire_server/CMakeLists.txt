add_executable(fire_server main.cc fire_server_app.cc)
target_link_libraries(fire_server PRIVATE wildfire_dds)
wildfire_warnings(fire_server)
