#!/usr/bin/env python3
"""Writes the bad-input corpus of tests/apps/bad_inputs_test.cc.

Every file is one realistic mutation of a shipped file (the CMU BVH 115_06 cut to 3 frames,
tests/data/mocap/tiny.mvnx, configs/lift_box.yaml, models/icub/robot.yaml,
data/demos/manifest.yaml cut to two entries, a ProMP file, a weights file). The unmutated
bases are in base/ and must be accepted. Run from the repository root:
    python3 tests/data/bad_inputs/make_corpus.py
"""
import os
import re
import shutil

ROOT = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.normpath(os.path.join(ROOT, "..", "..", ".."))
UP = "../../../../"  # from tests/data/bad_inputs/<format>/ to the repository root


def read(rel):
    with open(os.path.join(REPO, rel), encoding="utf-8") as f:
        return f.read()


def write(sub, name, text):
    d = os.path.join(ROOT, sub)
    os.makedirs(d, exist_ok=True)
    mode = "wb" if isinstance(text, bytes) else "w"
    with open(os.path.join(d, name), mode) as f:
        f.write(text)


def once(text, old, new):
    assert text.count(old) >= 1, old
    return text.replace(old, new, 1)


def strip_comments(text):
    out = []
    for line in text.splitlines():
        line = re.sub(r"\s+#.*$", "", line)
        if line.strip() and not line.lstrip().startswith("#"):
            out.append(line)
    return "\n".join(out) + "\n"


# ---------------------------------------------------------------- BVH
cmu = read("data/cmu/115/115_06.bvh").splitlines()
motion = cmu.index("MOTION")
hier = cmu[:motion]
frames = cmu[motion + 3:motion + 6]


def bvh(h=None, n="3", dt=".0166667", f=None):
    h = hier if h is None else h
    f = frames if f is None else f
    return "\n".join(h + ["MOTION", "Frames: " + n, "Frame Time: " + dt] + f) + "\n"


def set_value(line, index, value):
    v = line.split()
    v[index] = value
    return " ".join(v)


def frames_with(frame, index, value):
    f = list(frames)
    f[frame] = set_value(f[frame], index, value)
    return f


write("base", "base.bvh", bvh())
B = "bvh"
write(B, "frame_time_1e308.bvh", bvh(dt="1e308"))
write(B, "frame_time_in_ms.bvh", bvh(dt="33.3333"))
write(B, "frame_time_zero.bvh", bvh(dt="0"))
write(B, "frame_time_negative.bvh", bvh(dt="-.0166667"))
write(B, "frame_time_nan.bvh", bvh(dt="nan"))
write(B, "frame_time_inf.bvh", bvh(dt="inf"))
write(B, "frame_time_text.bvh", bvh(dt="fast"))
write(B, "frame_time_denormal.bvh", bvh(dt="1e-320"))
write(B, "root_x_1e308.bvh", bvh(f=frames_with(1, 0, "1e308")))
write(B, "root_y_1e6.bvh", bvh(f=frames_with(2, 1, "1e6")))
write(B, "root_z_1e308_first_frame.bvh", bvh(f=frames_with(0, 2, "-1e308")))
write(B, "rotation_1e308.bvh", bvh(f=frames_with(1, 4, "1e308")))
write(B, "value_nan.bvh", bvh(f=frames_with(1, 7, "nan")))
write(B, "value_inf.bvh", bvh(f=frames_with(2, 9, "-inf")))
write(B, "value_overflow.bvh", bvh(f=frames_with(1, 3, "1e400")))
write(B, "value_text.bvh", bvh(f=frames_with(1, 5, "1.2.3")))
write(B, "frames_zero.bvh", bvh(n="0"))
write(B, "frames_negative.bvh", bvh(n="-3"))
write(B, "frames_huge.bvh", bvh(n="99999999999"))
write(B, "frames_text.bvh", bvh(n="three"))
write(B, "frames_more_lines.bvh", bvh(n="2"))
write(B, "frames_fewer_lines.bvh", bvh(n="5"))
write(B, "frame_line_short.bvh", bvh(f=[frames[0], " ".join(frames[1].split()[:-1]), frames[2]]))
write(B, "frame_line_long.bvh", bvh(f=[frames[0], frames[1] + " 0", frames[2]]))
write(B, "truncated_hierarchy.bvh", "\n".join(hier[:100]) + "\n")
write(B, "no_motion.bvh", "\n".join(hier) + "\n")
write(B, "no_frame_time.bvh", "\n".join(hier + ["MOTION", "Frames: 3"] + frames) + "\n")
h = list(hier)
h[h.index("\tJOINT RHipJoint")] = "\tJOINT LHipJoint"
write(B, "duplicate_joint.bvh", bvh(h=h))
write(B, "unknown_channel.bvh",
      bvh(h=[x.replace("Zrotation Yrotation Xrotation", "Wrotation Yrotation Xrotation", 1)
             if i == 8 else x for i, x in enumerate(hier)]))
write(B, "channel_count_7.bvh", bvh(h=[x.replace("CHANNELS 3", "CHANNELS 7") if i == 8 else x
                                       for i, x in enumerate(hier)]))
write(B, "channel_count_text.bvh", bvh(h=[x.replace("CHANNELS 3", "CHANNELS three")
                                          if i == 8 else x for i, x in enumerate(hier)]))
write(B, "offset_nan.bvh", bvh(h=[x.replace("OFFSET 1.78158", "OFFSET nan") for x in hier]))
write(B, "offset_1e308.bvh", bvh(h=[x.replace("OFFSET 1.78158", "OFFSET 1e308") for x in hier]))
write(B, "missing_offset.bvh", bvh(h=[x for i, x in enumerate(hier) if i != 7]))
write(B, "missing_channels.bvh", bvh(h=[x for i, x in enumerate(hier) if i != 8]))
write(B, "missing_brace.bvh", bvh(h=hier[:-1]))
write(B, "two_roots.bvh", "\n".join(hier + hier) + "\nMOTION\n")
write(B, "empty.bvh", "")
write(B, "binary.bvh", bytes(range(256)) * 4)
write(B, "mvnx_renamed.bvh", read("tests/data/mocap/tiny.mvnx"))
deep = ["HIERARCHY", "ROOT Hips", "{", "OFFSET 0 0 0",
        "CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation"]
for i in range(300):
    deep += ["JOINT J%d" % i, "{", "OFFSET 0 0 1", "CHANNELS 0"]
deep += ["End Site", "{", "OFFSET 0 0 1", "}"] + ["}"] * 301
write(B, "nested_300_joints.bvh", "\n".join(deep + ["MOTION", "Frames: 1", "Frame Time: .01",
                                                   "0 0 0 0 0 0"]) + "\n")

# ---------------------------------------------------------------- MVNX
tiny = read("tests/data/mocap/tiny.mvnx")
write("base", "base.mvnx", tiny)
M = "mvnx"
write(M, "frame_rate_1e308.mvnx", once(tiny, 'frameRate="60"', 'frameRate="1e308"'))
write(M, "frame_rate_zero.mvnx", once(tiny, 'frameRate="60"', 'frameRate="0"'))
write(M, "frame_rate_2000.mvnx", once(tiny, 'frameRate="60"', 'frameRate="2000"'))
write(M, "frame_rate_nan.mvnx", once(tiny, 'frameRate="60"', 'frameRate="nan"'))
write(M, "frame_rate_missing.mvnx", once(tiny, ' frameRate="60"', ""))
write(M, "position_1e308.mvnx", once(tiny, "<position>0.1 0 1 0.1 0 1.5",
                                     "<position>0.1 0 1e308 0.1 0 1.5"))
write(M, "position_1e6.mvnx", once(tiny, "<position>0.2 0 1 0.2 0 1.5",
                                   "<position>0.2 0 1 1e6 0 1.5"))
write(M, "position_nan.mvnx", once(tiny, "<position>0.2 0 1 0.2 0 1.5",
                                   "<position>0.2 0 nan 0.2 0 1.5"))
write(M, "position_short.mvnx", once(tiny, "<position>0.2 0 1 0.2 0 1.5",
                                     "<position>0.2 0 1 0.2 0"))
write(M, "com_1e308.mvnx", once(tiny, "<centerOfMass>0.1 0 1.2", "<centerOfMass>1e308 0 1.2"))
write(M, "com_200m.mvnx", once(tiny, "<centerOfMass>0.2 0 1.2", "<centerOfMass>0.2 0 200"))
write(M, "com_inf.mvnx", once(tiny, "<centerOfMass>0.2 0 1.2", "<centerOfMass>0.2 inf 1.2"))
write(M, "com_missing_in_one_frame.mvnx",
      once(tiny, "\t\t\t\t<centerOfMass>0.1 0 1.2 0 0 0 0 0 0</centerOfMass>\n", ""))
write(M, "time_decreasing.mvnx", once(tiny, 'time="33"', 'time="10"'))
write(M, "time_repeated.mvnx", once(tiny, 'time="33"', 'time="17"'))
write(M, "time_text.mvnx", once(tiny, 'time="33"', 'time="soon"'))
frame2 = tiny[tiny.index('\t\t\t<frame time="33"'):tiny.index("\t\t</frames>")]
write(M, "frame_repeated.mvnx", once(tiny, "\t\t</frames>", frame2 + "\t\t</frames>"))
write(M, "subject_segment_count_3.mvnx", once(tiny, 'segmentCount="2">\n\t\t<segments>',
                                              'segmentCount="3">\n\t\t<segments>'))
write(M, "frames_segment_count_1.mvnx", once(tiny, '<frames segmentCount="2">',
                                             '<frames segmentCount="1">'))
write(M, "segment_count_text.mvnx", once(tiny, '<frames segmentCount="2">',
                                         '<frames segmentCount="two">'))
write(M, "undefined_entity_text.mvnx", once(tiny, "tiny &amp; synthetic", "tiny &synth; data"))
write(M, "undefined_entity_attribute.mvnx", once(tiny, 'label="tiny &lt;test&gt;"',
                                                 'label="tiny &test;"'))
write(M, "joint_unknown_segment.mvnx", once(tiny, "<connector2>Child/", "<connector2>Arm/"))
write(M, "duplicate_segment.mvnx", once(tiny, 'label="Child" id="2"', 'label="Root" id="2"'))
write(M, "segment_id_text.mvnx", once(tiny, 'label="Child" id="2"', 'label="Child" id="two"'))
write(M, "point_offset_nan.mvnx", once(tiny, "<pos_s>0 0 0.5", "<pos_s>0 nan 0.5"))
write(M, "point_offset_1e308.mvnx", once(tiny, "<pos_s>0 0 0.5", "<pos_s>0 1e308 0.5"))
write(M, "quaternion_zero.mvnx", once(tiny, "<orientation>1 0 0 0 1 0 0 0</orientation>\n"
                                            "\t\t\t\t<position>0.1",
                                      "<orientation>0 0 0 0 1 0 0 0</orientation>\n"
                                      "\t\t\t\t<position>0.1"))
write(M, "truncated.mvnx", tiny[:tiny.index('<frame time="17"') + 30])
write(M, "mismatched_tag.mvnx", once(tiny, "</position>\n\t\t\t\t<centerOfMass>0.2",
                                     "</positon>\n\t\t\t\t<centerOfMass>0.2"))
write(M, "version_5.mvnx", once(tiny, '<mvnx version="4">', '<mvnx version="5">'))
write(M, "no_normal_frames.mvnx", tiny.replace('type="normal"', 'type="tpose"'))
write(M, "empty.mvnx", "")
write(M, "bvh_renamed.mvnx", bvh())
# Encodings and entities (libxml2 reader): Latin-1 bytes in a file declared UTF-8, an unknown
# encoding, entity declarations (internal, nested "billion laughs", external file).
write(M, "latin1_declared_utf8.mvnx",
      once(tiny, "tiny &amp; synthetic", "tiny &amp; synth\u00e9tic").encode("latin-1"))
write(M, "encoding_unknown.mvnx", once(tiny, 'encoding="UTF-8"', 'encoding="KOI-9"'))
write(M, "entity_internal.mvnx",
      once(once(tiny, '<mvnx version="4">', '<!DOCTYPE mvnx [<!ENTITY t "tiny">]>\n<mvnx version="4">'),
           "tiny &amp; synthetic", "&t; &amp; synthetic"))
laughs = "".join('<!ENTITY l%d "%s">\n' % (i, "&l%d;" % (i - 1) * 10 if i else "lol")
                 for i in range(10))
write(M, "entity_billion_laughs.mvnx",
      once(once(tiny, '<mvnx version="4">', "<!DOCTYPE mvnx [\n" + laughs + ']>\n<mvnx version="4">'),
           "tiny &amp; synthetic", "&l9;"))
write(M, "entity_external_file.mvnx",
      once(once(tiny, '<mvnx version="4">',
                '<!DOCTYPE mvnx [<!ENTITY p SYSTEM "file:///etc/passwd">]>\n<mvnx version="4">'),
           "tiny &amp; synthetic", "&p;"))

# ---------------------------------------------------------------- experiment configs
cfg = strip_comments(read("configs/lift_box.yaml"))
cfg = once(cfg, "robot: ../models/icub", "robot: " + UP + "models/icub")
cfg = once(cfg, "manifest: ../data/demos/manifest.yaml", "manifest: " + UP + "data/demos/manifest.yaml")
# The controller file embedded as the `controller:` mapping (the loader's other form), so that
# the mutations below can reach its keys.
ctrl = strip_comments(read("configs/controller_s1.yaml"))
cfg = once(cfg, "controller: controller_s1.yaml\n",
           "controller:\n" + "".join("  " + l + "\n" if l else "\n" for l in ctrl.splitlines()))
write("base", "lift_box.yaml", cfg)
C = "config"
write(C, "duplicate_rollout_duration.yaml",
      once(cfg, "  duration: 4.0\n", "  duration: 4.0\n  duration: 40.0\n"))
write(C, "duplicate_payload.yaml", cfg + "payload:\n  mass: 100.0\n  in_com: true\n")
write(C, "duplicate_robot.yaml", once(cfg, "demonstrations:", "robot: " + UP + "models\ndemonstrations:"))
write(C, "duplicate_flow_key.yaml", once(cfg, "{name: ags, label: AGS, budget: 2000}",
                                         "{name: ags, label: AGS, budget: 2000, budget: 5}"))
write(C, "duplicate_task.yaml", once(cfg, "    CoM:", "    Head:      {type: joints, group: neck, gain: 1}\n    CoM:"))
write(C, "deep_nesting.yaml", cfg + "extra: " + "[" * 5000 + "]" * 5000 + "\n")
write(C, "deep_nesting_map.yaml", cfg + "extra: " + "{a: " * 5000 + "1" + "}" * 5000 + "\n")
write(C, "unknown_key.yaml", once(cfg, "  duration: 4.0\n", "  duration: 4.0\n  durations: 4.0\n"))
write(C, "duration_text.yaml", once(cfg, "  duration: 4.0\n", "  duration: four\n"))
write(C, "duration_nan.yaml", once(cfg, "  duration: 4.0\n", "  duration: .nan\n"))
write(C, "duration_inf.yaml", once(cfg, "  duration: 4.0\n", "  duration: .inf\n"))
write(C, "duration_negative.yaml", once(cfg, "  duration: 4.0\n", "  duration: -4.0\n"))
write(C, "mass_negative.yaml", once(cfg, "  mass: 1.0\n", "  mass: -1.0\n"))
write(C, "physics_unknown_solver.yaml",
      once(cfg, "  hold_time: 1.0\n", "  hold_time: 1.0\n  physics: {solver: Jacobi}\n"))
write(C, "physics_negative_iterations.yaml",
      once(cfg, "  hold_time: 1.0\n", "  hold_time: 1.0\n  physics: {iterations: -5}\n"))
write(C, "tab_indent.yaml", once(cfg, "  duration: 4.0\n", "\tduration: 4.0\n"))
write(C, "unclosed_flow.yaml", once(cfg, "{hips: 5,", "{hips: 5, ["))
write(C, "truncated.yaml", cfg[:cfg.index("controller:") + 30])
write(C, "empty.yaml", "")
write(C, "top_level_list.yaml", "- " + cfg.splitlines()[0] + "\n")
write(C, "binary.yaml", bytes(range(1, 256)) * 2)
write(C, "robot_removed.yaml", "\n".join(x for x in cfg.splitlines() if not x.startswith("robot:")) + "\n")
write(C, "variant_base_missing.yaml", "base: ../base/quick.yaml\noptimization:\n  convergence_set: all\n")
write(C, "variant_duplicate_base.yaml",
      "base: ../base/lift_box.yaml\nbase: " + UP + "configs/lift_box.yaml\noptimization:\n  convergence_set: all\n")
write(C, "variant_not_optimization.yaml", "base: ../base/lift_box.yaml\nrollout:\n  duration: 3.0\n")

# ---------------------------------------------------------------- robot.yaml
rob = strip_comments(read("models/icub/robot.yaml"))
rob = once(rob, "model: icub.xml", "model: " + UP + "models/icub/icub.xml")
write("base", "robot.yaml", rob)
R = "robot"
write(R, "duplicate_limit_joint.yaml", once(rob, "  l_knee:", "  l_hip_roll:       {torque: 1.0, velocity: 0.1}\n  l_knee:"))
write(R, "duplicate_name.yaml", once(rob, "name: icub\n", "name: icub\nname: other\n"))
write(R, "duplicate_frame.yaml", once(rob, "  right_foot: r_sole\n", "  right_foot: r_sole\n  left_foot: r_sole\n"))
write(R, "duplicate_group.yaml", once(rob, "  knees:", "  hips: [l_knee]\n  knees:"))
write(R, "model_is_directory.yaml", once(rob, "models/icub/icub.xml", "models/icub"))
write(R, "model_missing.yaml", once(rob, "models/icub/icub.xml", "models/icub/icub2.xml"))
write(R, "torque_nan.yaml", once(rob, "{torque: 37.0, velocity: 7.6}", "{torque: .nan, velocity: 7.6}"))
write(R, "unknown_key.yaml", rob + "colour: red\n")
LIMIT = "{torque: 37.0, velocity: 7.6}"
write(R, "torque_negative.yaml", once(rob, LIMIT, "{torque: -37.0, velocity: 7.6}"))
write(R, "torque_1e308.yaml", once(rob, LIMIT, "{torque: 1e308, velocity: 7.6}"))
write(R, "velocity_1e308.yaml", once(rob, LIMIT, "{torque: 37.0, velocity: 1e308}"))
write(R, "velocity_zero.yaml", once(rob, LIMIT, "{torque: 37.0, velocity: 0}"))
write(R, "deep_nesting.yaml", rob + "extra: " + "[" * 5000 + "]" * 5000 + "\n")
write(R, "syntax_error.yaml", once(rob, "frames:", "frames: ]"))
write(R, "empty.yaml", "")

# ---------------------------------------------------------------- manifest
man = read("data/demos/manifest.yaml")
entries = man.split("  - id: ")
man = "demonstrations:\n  - id: " + "  - id: ".join([entries[1], entries[5]])
man = strip_comments(man).replace("file: ../cmu/", "file: " + UP + "data/cmu/")
write("base", "manifest.yaml", man)
N = "manifest"
write(N, "duplicate_file.yaml", once(man, "    window: auto\n", "    window: auto\n    file: " + UP + "data/cmu/115/115_01.bvh\n"))
write(N, "duplicate_demonstrations.yaml", man + "demonstrations: []\n")
write(N, "file_is_directory.yaml", once(man, "data/cmu/115/115_06.bvh", "data/cmu/115"))
write(N, "file_missing.yaml", once(man, "115_06.bvh", "115_60.bvh"))
write(N, "unknown_key.yaml", once(man, "    window: auto\n", "    window: auto\n    colour: red\n"))
write(N, "window_text.yaml", once(man, "    window: auto\n", "    window: soon\n"))
write(N, "not_a_list.yaml", "demonstrations: r1\n")
write(N, "empty.yaml", "")

# ---------------------------------------------------------------- ProMP JSON
promp = ('{"format": "wbmo-promp", "version": 1, "basis": {"n_bf": 2, "width": 0.2}, '
         '"trajectories": ["waist_z", "com_x"], "duration": 4, "n_demos": 9, '
         '"mu_w": [0.62, 0.55, 0.01, -0.02], '
         '"sigma_w": [[1e-4, 2e-5, 0, 0], [2e-5, 1e-4, 0, 0], [0, 0, 4e-4, 0], [0, 0, 0, 4e-4]], '
         '"sigma_y": [1e-6, 1e-6]}\n')
write("base", "promp.json", promp)
P = "promp"
write(P, "sigma_w_1e308.json", once(promp, "[[1e-4,", "[[1e308,"))
write(P, "sigma_w_all_1e300.json", promp.replace("1e-4", "1e300").replace("4e-4", "1e300"))
write(P, "sigma_w_1e309.json", once(promp, "[[1e-4,", "[[1e309,"))
write(P, "sigma_w_asymmetric.json", once(promp, "[2e-5, 1e-4", "[3e-5, 1e-4"))
write(P, "sigma_w_not_psd.json", once(promp, "[[1e-4, 2e-5", "[[1e-4, 2e-3").replace("[2e-5, 1e-4", "[2e-3, 1e-4"))
write(P, "sigma_w_negative_diagonal.json", once(promp, "[0, 0, 4e-4, 0]", "[0, 0, -4e-4, 0]"))
write(P, "sigma_w_short_row.json", once(promp, "[0, 0, 0, 4e-4]", "[0, 0, 4e-4]"))
write(P, "mu_w_1e308.json", once(promp, "0.62", "1e308"))
write(P, "mu_w_short.json", once(promp, "0.62, ", ""))
write(P, "sigma_y_1e308.json", once(promp, '"sigma_y": [1e-6', '"sigma_y": [1e308'))
write(P, "duration_1e308.json", once(promp, '"duration": 4', '"duration": 1e308'))
write(P, "width_1e308.json", once(promp, '"width": 0.2', '"width": 1e308'))
write(P, "n_bf_huge.json", once(promp, '"n_bf": 2', '"n_bf": 1000000000'))
write(P, "n_demos_negative.json", once(promp, '"n_demos": 9', '"n_demos": -9'))
write(P, "unknown_key.json", once(promp, '"n_demos": 9', '"n_demos": 9, "colour": "red"'))
write(P, "trajectories_empty.json", once(promp, '["waist_z", "com_x"]', "[]"))
write(P, "truncated.json", promp[:120])
write(P, "string_number.json", once(promp, "0.62", '"0.62"'))
write(P, "empty.json", "")

# ---------------------------------------------------------------- weights JSON
names = ["com_x[%d]" % i for i in range(5)] + ["waist_z[%d]" % i for i in range(5)]
vals = [-0.036, 0.016, 0.022, -0.002, 0.010, 0.673, 0.442, 0.394, 0.625, 0.607]
w = "{" + ", ".join('"%s": %s' % (n, v) for n, v in zip(names, vals)) + "}\n"
write("base", "weights.json", w)
W = "weights"
write(W, "unknown_key_colour.json", once(w, "{", '{"colour": "red", '))
write(W, "unknown_variable_index.json", once(w, "}", ', "waist_z[5]": 0.6}'))
write(W, "missing_variable.json", once(w, '"com_x[0]": -0.036, ', ""))
write(W, "value_string.json", once(w, "0.673", '"0.673"'))
write(W, "value_1e309.json", once(w, "0.673", "1e309"))
write(W, "value_null.json", once(w, "0.673", "null"))
write(W, "array_short.json", "[" + ", ".join(str(v) for v in vals[:9]) + "]\n")
write(W, "array_with_text.json", "[" + ", ".join(str(v) for v in vals[:9]) + ', "x"]\n')
write(W, "x_with_extra_key.json", '{"x": [' + ", ".join(str(v) for v in vals) + '], "y": 1}\n')
write(W, "not_json.json", w.replace(":", "="))
write(W, "top_level_number.json", "0.5\n")
write(W, "empty.json", "")
