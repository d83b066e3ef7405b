# The shipped human demonstrations: the paper's Table I (r = back kept straight, s = back bent),
# nine box lifts from the floor by ONE person, CMU subject 115 (../cmu/115/README.md).
# Every window is detected automatically (src/wbmo/mocap/lift.h); each clip holds exactly one
# lift, so `auto` needs no hint, and both feet stay within 3 cm (no per-entry step limit).
# Frame rate: the files' 60 fps, no `frame_rate` override. Checked from the motion (README.md,
# "Frame rate"): at 60 fps the lifts take 2.1-2.7 s and the centre of mass accelerates downwards
# at most 0.24 g; at 120 fps (the rate the older conversions gave) the pelvis would drop at up
# to 0.9 g. data/demos/README.md gives every measurement. Files are relative to this manifest.
demonstrations:
  # Straight back: CMU "picking box up, bending knees"; measured squats (pelvis drops 0.40-0.49
  # leg lengths, knees 120-133 deg, trunk 20-29 deg from vertical at the lowest hand point).
  - id: r1
    file: ../cmu/115/115_06.bvh
    window: auto              # 0.83-2.93 s
    group: straight
  - id: r2
    file: ../cmu/115/115_07.bvh
    window: auto              # 1.08-3.63 s
    group: straight
  - id: r3
    file: ../cmu/115/115_08.bvh
    window: auto              # 1.30-4.02 s
    group: straight
  - id: r4
    file: ../cmu/115/115_09.bvh
    window: auto              # 1.05-3.35 s
    group: straight
  # Bent back: CMU "pick box up, bend from waist"; measured stoops (pelvis drops <= 0.05 leg
  # lengths, knees 30-45 deg, trunk 69-78 deg from vertical at the lowest hand point).
  - id: s1
    file: ../cmu/115/115_01.bvh
    window: auto              # 1.27-3.50 s
    group: bent
  - id: s2
    file: ../cmu/115/115_02.bvh
    window: auto              # 0.65-3.33 s
    group: bent
  - id: s3
    file: ../cmu/115/115_03.bvh
    window: auto              # 1.10-3.82 s
    group: bent
  - id: s4
    file: ../cmu/115/115_04.bvh
    window: auto              # 0.83-3.22 s
    group: bent
  - id: s5
    file: ../cmu/115/115_05.bvh
    window: auto              # 1.83-4.22 s
    group: bent
