exit_code: 1
inputs:
  campaign.toml: 806bbe129e0f43ef9ea868ee4637f6cb9c32570c501afe733c1b655590f7bd64
  sample_logs/abdomen_02000rpm_r1.csv: ''
  sample_logs/abdomen_02000rpm_r2.csv: ''
  sample_logs/abdomen_03000rpm_r1.csv: ''
  sample_logs/abdomen_03000rpm_r2.csv: ''
  sample_logs/abdomen_04000rpm_r1.csv: ''
  sample_logs/abdomen_04000rpm_r2.csv: ''
  sample_logs/abdomen_05000rpm_r1.csv: ''
  sample_logs/abdomen_05000rpm_r2.csv: ''
  sample_logs/abdomen_06000rpm_r1.csv: ''
  sample_logs/abdomen_06000rpm_r2.csv: ''
  sample_logs/chest_02000rpm_r1.csv: ''
  sample_logs/chest_02000rpm_r2.csv: ''
  sample_logs/chest_03000rpm_r1.csv: ''
  sample_logs/chest_03000rpm_r2.csv: ''
  sample_logs/chest_04000rpm_r1.csv: ''
  sample_logs/chest_04000rpm_r2.csv: ''
  sample_logs/chest_05000rpm_r1.csv: ''
  sample_logs/chest_05000rpm_r2.csv: ''
  sample_logs/chest_06000rpm_r1.csv: ''
  sample_logs/chest_06000rpm_r2.csv: ''
  sample_logs/skull_and_forehead_02000rpm_r1.csv: ''
  sample_logs/skull_and_forehead_02000rpm_r2.csv: ''
  sample_logs/skull_and_forehead_03000rpm_r1.csv: ''
  sample_logs/skull_and_forehead_03000rpm_r2.csv: ''
  sample_logs/skull_and_forehead_04000rpm_r1.csv: ''
  sample_logs/skull_and_forehead_04000rpm_r2.csv: ''
  sample_logs/skull_and_forehead_05000rpm_r1.csv: ''
  sample_logs/skull_and_forehead_05000rpm_r2.csv: ''
  sample_logs/skull_and_forehead_06000rpm_r1.csv: ''
  sample_logs/skull_and_forehead_06000rpm_r2.csv: ''
overall:
  limiting_region: skull_and_forehead
  regions_not_assessed:
  - face
  - neck
  - back_and_shoulders
  - pelvis
  - upper_arms_and_elbow_joints
  - lower_arms_and_wrist_joints
  - hands_and_fingers
  - thighs_and_knees
  - lower_legs
  status: bounded
  verdict: FAIL
regions:
  abdomen:
    allowed: bounded
    chosen_model: intercept
    conservative: bounded
    n_trials: 10
    verdict: FAIL
  chest:
    allowed: bounded
    chosen_model: intercept
    conservative: bounded
    n_trials: 10
    verdict: FAIL
  skull_and_forehead:
    allowed: bounded
    chosen_model: intercept
    conservative: bounded
    n_trials: 10
    verdict: FAIL
rejected: []
trials:
  abdomen_02000rpm_r1: PASS 1 impact(s)
  abdomen_02000rpm_r2: PASS 1 impact(s)
  abdomen_03000rpm_r1: PASS 2 impact(s)
  abdomen_03000rpm_r2: PASS 1 impact(s)
  abdomen_04000rpm_r1: PASS 1 impact(s)
  abdomen_04000rpm_r2: PASS 2 impact(s)
  abdomen_05000rpm_r1: PASS 2 impact(s)
  abdomen_05000rpm_r2: PASS 2 impact(s)
  abdomen_06000rpm_r1: FAIL 2 impact(s)
  abdomen_06000rpm_r2: FAIL 1 impact(s)
  chest_02000rpm_r1: PASS 2 impact(s)
  chest_02000rpm_r2: PASS 2 impact(s)
  chest_03000rpm_r1: PASS 2 impact(s)
  chest_03000rpm_r2: PASS 2 impact(s)
  chest_04000rpm_r1: FAIL 2 impact(s)
  chest_04000rpm_r2: FAIL 2 impact(s)
  chest_05000rpm_r1: FAIL 1 impact(s)
  chest_05000rpm_r2: FAIL 2 impact(s)
  chest_06000rpm_r1: FAIL 1 impact(s)
  chest_06000rpm_r2: FAIL 2 impact(s)
  skull_and_forehead_02000rpm_r1: FAIL 2 impact(s)
  skull_and_forehead_02000rpm_r2: FAIL 2 impact(s)
  skull_and_forehead_03000rpm_r1: FAIL 2 impact(s)
  skull_and_forehead_03000rpm_r2: FAIL 2 impact(s)
  skull_and_forehead_04000rpm_r1: FAIL 2 impact(s)
  skull_and_forehead_04000rpm_r2: FAIL 2 impact(s)
  skull_and_forehead_05000rpm_r1: FAIL 2 impact(s)
  skull_and_forehead_05000rpm_r2: FAIL 1 impact(s)
  skull_and_forehead_06000rpm_r1: FAIL 1 impact(s)
  skull_and_forehead_06000rpm_r2: FAIL 1 impact(s)
