target_sources(evorof PRIVATE engine.cc experiment.cc factory_controllers.cc individual.cc island.cc
                              row_file.cc run_directory.cc selection.cc)
