smc_add_plant_plugin(maglev maglev.cc)
