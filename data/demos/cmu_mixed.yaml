# The earlier demonstration set (until 2026-12): 2 straight + 3 bent lifts of CMU subjects 13 and
# 26, 30 fps clips. No longer the shipped set (that is manifest.yaml: subject 115); kept for
# tests and extra experiments (e.g. the 13_29 bend-overs that are left out). Every window is
# detected automatically (src/wbmo/mocap/lift.h); `auto@T` picks the detected lift containing
# time T (s). Files are relative to this manifest.
# Frame rate: these clips are timed at the files' 30 fps; the motion agrees (13_29's jumping
# jacks fall at ~1 g while airborne, ../cmu/README.md). 74_07, 74_08, 75_19 and 77_08 (not
# used here) move implausibly fast at 30 fps: an entry using them needs `frame_rate: 15`.
demonstrations:
  # Straight back: the two complete deep squats in 13_29 (one subject, arms hanging low).
  - id: r1
    file: ../cmu/13_29.bvh
    window: auto@33.0         # squat A, README 31.6-34.5 s
    group: straight
    max_foot_motion: 0.07
    note: >-
      squat A: the right foot slides about 7 cm at 31.8 s without leaving the floor and ends
      5.0 cm from where it started, just over the 5 cm step limit; accepted with 7 cm
  - id: r2
    file: ../cmu/13_29.bvh
    window: auto@36.3         # squat B, README 34.7-37.6 s
    group: straight
  # Bent back: two stoops of subject 26 and the second bend-over of 13_29. Bend-overs 1 and 3
  # of 13_29 are left out: their picking hand starts raised overhead (README in this folder).
  - id: s1
    file: ../cmu/26_11.bvh
    window: auto              # bend, lift: both hands, trunk ~120 deg, knees ~40 deg
    group: bent
  - id: s2
    file: ../cmu/26_10.bvh
    window: auto              # bend, lift: both hands, trunk ~86 deg with deep knees
    group: bent
  - id: s3
    file: ../cmu/13_29.bvh
    window: auto@19.0         # bend-over 2 (left hand), README 18.3-19.9 s
    group: bent
