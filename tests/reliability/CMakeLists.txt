# Fault injection through the built `sweep`: hostile inputs, database paths, read-only
# query, damaged files, signals, a full disk (fault_injection.sh); outputs, the writer lock
# by file identity, the dry run, bounds, stdout errors, refused databases and messages
# (fault_injection_hostile.sh); and the random-kill loop.
add_test(NAME reliability.fault_injection
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fault_injection.sh $<TARGET_FILE:sweep>)
add_test(NAME reliability.fault_injection_hostile
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fault_injection_hostile.sh $<TARGET_FILE:sweep>)
add_test(NAME reliability.random_kill
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/random_kill.sh $<TARGET_FILE:sweep> 10)
set_tests_properties(reliability.fault_injection reliability.fault_injection_hostile
                     reliability.random_kill PROPERTIES TIMEOUT 300)
