smc_add_plant_plugin(linear linear.cc)
