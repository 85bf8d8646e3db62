# The live view's page is compiled in (live/index.html as a string), so the
# station serves it from itself, whatever the working directory.
set(live_page ${CMAKE_CURRENT_SOURCE_DIR}/live/index.html)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${live_page})
file(READ ${live_page} WILDFIRE_LIVE_PAGE)
string(FIND "${WILDFIRE_LIVE_PAGE}" ")wflive\"" clash)
if(NOT clash EQUAL -1)
  message(FATAL_ERROR "live/index.html contains the raw-string delimiter )wflive\"")
endif()
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/live_page.cc.in
  "namespace wildfire {\nextern const char* const kLivePage;\nconst char* const kLivePage = R\"wflive(@WILDFIRE_LIVE_PAGE@)wflive\";\n}\n")
configure_file(${CMAKE_CURRENT_BINARY_DIR}/live_page.cc.in ${CMAKE_CURRENT_BINARY_DIR}/live_page.cc @ONLY)

# cpp-httplib (Debian's libcpp-httplib-dev): the live view's HTTP server.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)

# wildfire_live: the live view (its sink, state and server), apart for its unit test.
add_library(wildfire_live STATIC live_view.cc ${CMAKE_CURRENT_BINARY_DIR}/live_page.cc)
target_include_directories(wildfire_live PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wildfire_live PUBLIC wildfire_core PRIVATE PkgConfig::HTTPLIB)
wildfire_warnings(wildfire_live)

add_executable(ground_station main.cc ground_station_app.cc)
target_link_libraries(ground_station PRIVATE wildfire_dds wildfire_live)
wildfire_warnings(ground_station)
