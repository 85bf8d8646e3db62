# DDS types generated at build time with Debian's fastddsgen, the QoS profile,
# and wildfire_dds: the one library that converts IDL <-> core types.
find_program(FASTDDSGEN fastddsgen REQUIRED)
set(gen ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(gen_files ${gen}/wildfire.cxx ${gen}/wildfire.h ${gen}/wildfirePubSubTypes.cxx ${gen}/wildfirePubSubTypes.h)
add_custom_command(
  OUTPUT ${gen_files}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${gen}
  COMMAND ${FASTDDSGEN} -replace -cs -d ${gen} ${CMAKE_CURRENT_SOURCE_DIR}/wildfire.idl > ${gen}/fastddsgen.log
  DEPENDS wildfire.idl
  COMMENT "fastddsgen wildfire.idl")
# Generated code: no project warnings, included as a system directory.
add_library(wildfire_msgs STATIC ${gen}/wildfire.cxx ${gen}/wildfirePubSubTypes.cxx)
target_include_directories(wildfire_msgs SYSTEM PUBLIC ${gen})
target_link_libraries(wildfire_msgs PUBLIC fastrtps fastcdr)

add_library(wildfire_dds STATIC convert.cc dds_node.cc view_sync.cc world_feed.cc)
target_include_directories(wildfire_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wildfire_dds PUBLIC wildfire_core wildfire_msgs Threads::Threads)
target_compile_definitions(wildfire_dds PRIVATE WILDFIRE_QOS_XML="${CMAKE_CURRENT_SOURCE_DIR}/qos.xml")
wildfire_warnings(wildfire_dds)
