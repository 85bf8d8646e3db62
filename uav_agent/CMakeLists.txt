add_executable(uav_agent main.cc uav_agent_app.cc)
target_link_libraries(uav_agent PRIVATE wildfire_dds)
wildfire_warnings(uav_agent)
