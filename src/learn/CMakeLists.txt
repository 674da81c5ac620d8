biped_library(learn SOURCES state_grid.cc train_config.cc q_table.cc q_policy.cc evaluator.cc
              trainer.cc train_checks.cc paper_analysis.cc reproduce.cc
              randomize.cc training_env.cc estimator.cc planning.cc DEPS biped_control
              PRIVATE_DEPS yaml-cpp)
