biped_library(learn SOURCES state_grid.cc train_config.cc q_table.cc q_policy.cc evaluator.cc
              trainer.cc DEPS biped_control)
