# the replay benchmark's reference reader (liblcm's lcm_eventlog loop); run_replay_bench.sh
# times it beside hilkit replay info/csv and lcm-logplayer on a log of >= 1 GB. Not in CI.
add_executable(hk_replay_lcmread hk_replay_lcmread.c)
target_link_libraries(hk_replay_lcmread PRIVATE hk_lcm_types)
