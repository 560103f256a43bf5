add_subdirectory(aircraft_longitudinal)
add_subdirectory(linear)
add_subdirectory(inverted_pendulum)
add_subdirectory(maglev)
add_subdirectory(flexible_joint)

# The shipped plants go to the installed plugin folder the loader searches.
install(TARGETS aircraft_longitudinal linear inverted_pendulum maglev flexible_joint
        LIBRARY DESTINATION ${SMC_INSTALL_PLUGIN_DIR})
# The second entry is the wheel's layout (framework/python): smc/plugins beside smc's libraries.
set_target_properties(aircraft_longitudinal linear inverted_pendulum maglev flexible_joint PROPERTIES
  INSTALL_RPATH "$ORIGIN/../..;$ORIGIN/..")
if(TARGET smc_python)
  install(TARGETS aircraft_longitudinal linear inverted_pendulum maglev flexible_joint
          LIBRARY DESTINATION smc/plugins COMPONENT smc_wheel EXCLUDE_FROM_ALL)
endif()
