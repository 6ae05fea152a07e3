target_sources(evorof PRIVATE cge_controller.cc ann_controller.cc snn_controller.cc
                              cpg_controller.cc sine_controller.cc controller_factory.cc)
