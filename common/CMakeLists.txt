# wildfire_core: the pure model, controller, metrics, config and the protocol
# (both modes, lockstep/ and free_running/). No DDS header here (scripts/test.sh checks it).
add_library(wildfire_core STATIC
  comm/link_model.cc
  radio/channel.cc
  radio/channel_mac.cc
  config/flags.cc
  config/load_scenario.cc
  control/baselines.cc
  control/battery.cc
  control/controller.cc
  control/initial_team.cc
  io/console.cc
  io/fire_inputs.cc
  io/npy.cc
  io/run_recorder.cc
  io/run_writer.cc
  metrics/fire_watch.cc
  metrics/battery_book.cc
  metrics/run_summary.cc
  metrics/team_metrics.cc
  model/coverage.cc
  model/fire_model.cc
  model/fire_view.cc
  protocol/frame_publisher.cc
  protocol/messages.cc
  protocol/startup_gate.cc
  protocol/free_running/agent.cc
  protocol/free_running/clock.cc
  protocol/free_running/station.cc
  protocol/lockstep/agent.cc
  protocol/lockstep/clock.cc
  protocol/lockstep/radio_medium.cc
  protocol/lockstep/station.cc
  protocol/view_assembler.cc
  sim/world.cc
  sim/worker_pool.cc
)
target_include_directories(wildfire_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wildfire_core PUBLIC yaml-cpp Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads)
wildfire_warnings(wildfire_core)
