biped_library(learn SOURCES state_grid.cc train_config.cc q_table.cc q_policy.cc evaluator.cc
              trainer.cc lqr_prior.cc greedy_check.cc checkpoint.cc train_seeds.cc train_checks.cc train_config_writer.cc paper_analysis.cc reproduce.cc
              randomize.cc training_episode.cc estimator.cc planning.cc DEPS biped_control biped_identify
              PRIVATE_DEPS yaml-cpp)
