# wildfire_security: DDS Security for one process (keystore checks and the
# participant's security properties); only OpenSSL's libcrypto and Fast DDS's QoS.
find_package(OpenSSL REQUIRED)
add_library(wildfire_security STATIC security.cc)
target_include_directories(wildfire_security PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(wildfire_security PUBLIC fastrtps PRIVATE OpenSSL::Crypto)
wildfire_warnings(wildfire_security)

# wildfire_dds: the DDS transport of the protocol, the one library that sees
# both IDL and core types.
# The topic table (topics.cc) needs no generated code: wildfire_topics prints it
# and the permissions scripts/make_keystore.sh writes.
add_library(wildfire_topics_table STATIC topics.cc)
target_include_directories(wildfire_topics_table PUBLIC ${PROJECT_SOURCE_DIR})
wildfire_warnings(wildfire_topics_table)
add_executable(wildfire_topics wildfire_topics.cc)
target_link_libraries(wildfire_topics PRIVATE wildfire_topics_table wildfire_core)
wildfire_warnings(wildfire_topics)

add_library(wildfire_dds STATIC convert.cc dds_node.cc links.cc range_filter.cc)
target_include_directories(wildfire_dds PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(wildfire_dds PUBLIC wildfire_core wildfire_msgs wildfire_security
                                          wildfire_topics_table Threads::Threads)
target_compile_definitions(wildfire_dds PRIVATE WILDFIRE_QOS_XML="${PROJECT_SOURCE_DIR}/idl/qos.xml")
wildfire_warnings(wildfire_dds)
