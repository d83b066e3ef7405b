// URDF support. MuJoCo 2.2.2 reads URDF through mj_loadXML, but a URDF has no
// floating base, no actuators and no sites, and MuJoCo fuses fixed-joint links (the
// usual sole/hand frames) into their parents. LoadUrdfAsMjcf therefore (both files are
// edited as tinyxml2 documents, never as text):
//   1. copies the URDF to a temporary file with a
//      <mujoco><compiler fusestatic="false" meshdir="<urdf folder>/"/></mujoco>
//      first child of <robot> (unless <robot> has a <mujoco> child of its own): fixed links
//      stay as bodies, meshes resolve from the URDF's folder;
//   2. loads it and writes it back as MJCF (mj_saveLastXML into a temporary file);
//   3. completes that MJCF: a <freejoint name="root"/> on the root link (the first body
//      under <worldbody>), a <site> with the body's name inside every body named in
//      `site_bodies` (the frame roles), a floor plane geom named "floor" and a light on the
//      world body (unless a geom of that name exists; a link named "floor" is a body of the
//      robot like any other, MuJoCo names are per object type), <option timestep="0.001"/>
//      (unless given), joint armature 0.01 kg m^2 in an empty <default>, and one PD servo
//      per hinge joint:
//        <general joint=J gainprm="kp" biastype="affine" biasprm="0 -kp -kv"
//                 forcelimited="true" forcerange="-tau_max tau_max"/>
//   4. loads that MJCF and deletes the temporary files.
// Joint ranges come from the URDF <limit lower upper> (continuous joints have none and
// are rejected by the loader); torque limits and gains come from robot.yaml. A URDF that is
// not well-formed XML is an error at its line.
// mj_loadXML keeps global state ("last model"), so the caller serializes loads.
#pragma once

#include <filesystem>
#include <map>
#include <set>
#include <string>

#include <mujoco/mujoco.h>

namespace wbmo::robot {

// Default URDF servo gains when robot.yaml gives none: kp = 10 tau_max (the servo
// saturates at 0.1 rad of error), kv = 0.05 kp.
inline constexpr double kDefaultUrdfKpPerTorque = 10.0;  // 1/rad
inline constexpr double kDefaultUrdfKvPerKp = 0.05;      // s
inline constexpr double kDefaultUrdfArmature = 0.01;     // kg m^2

struct UrdfServo {
  double torque_limit = 0.0;  // N m
  double kp = 0.0;            // N m / rad
  double kv = 0.0;            // N m s / rad
};

// Returns a new mjModel (caller owns, mj_deleteModel). `servos`: joint name -> servo;
// every hinge joint of the URDF must have one. Throws wbmo::Error naming the file.
mjModel* LoadUrdfAsMjcf(const std::filesystem::path& urdf,
                        const std::map<std::string, UrdfServo>& servos,
                        const std::set<std::string>& site_bodies);

}  // namespace wbmo::robot
