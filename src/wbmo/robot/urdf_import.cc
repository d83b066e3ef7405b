#include "wbmo/robot/urdf_import.h"

#include <unistd.h>

#include <atomic>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

#include <fmt/format.h>
#include <tinyxml2.h>

#include "wbmo/common/error.h"

namespace wbmo::robot {
namespace {

namespace fs = std::filesystem;

// Temporary files removed when this goes out of scope.
struct TempFiles {
  std::vector<fs::path> paths;
  ~TempFiles() {
    std::error_code ec;
    for (const auto& p : paths) fs::remove(p, ec);
  }
  fs::path Make(const std::string& ext) {
    static std::atomic<int> counter{0};
    const fs::path p = fs::temp_directory_path() /
                       fmt::format("wbmo_urdf_{}_{}{}", ::getpid(), counter.fetch_add(1), ext);
    paths.push_back(p);
    return p;
  }
};

std::string ReadText(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) Fail({file.string(), 0, ""}, "cannot open file");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Parses `text` (read from `file`) into `doc`; a malformed file is an error at its line.
void Parse(const std::string& text, const std::string& file, tinyxml2::XMLDocument* doc) {
  if (doc->Parse(text.data(), text.size()) == tinyxml2::XML_SUCCESS) return;
  // ErrorStr() is "Error=<name> ErrorID=<id> (<hex>) Line number=<line>[: <detail>]".
  const std::string str = doc->ErrorStr();
  const std::size_t colon = str.find(": ", str.find("Line number="));
  const std::string detail = colon == std::string::npos ? "" : ": " + str.substr(colon + 2);
  Fail({file, doc->ErrorLineNum(), ""}, "not well-formed XML ({}{})", doc->ErrorName(), detail);
}

void Save(tinyxml2::XMLDocument& doc, const fs::path& file) {
  if (doc.SaveFile(file.string().c_str()) != tinyxml2::XML_SUCCESS)
    Fail({file.string(), 0, ""}, "cannot write temporary file");
}

// The first element named `name` in the subtree of `parent` (depth first, document order)
// whose attribute name="`value`", or nullptr.
tinyxml2::XMLElement* FindNamed(tinyxml2::XMLElement* parent, const char* element,
                                const std::string& value) {
  for (tinyxml2::XMLElement* e = parent->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const char* n = e->Attribute("name");
    if (std::strcmp(e->Name(), element) == 0 && n && value == n) return e;
    if (tinyxml2::XMLElement* found = FindNamed(e, element, value)) return found;
  }
  return nullptr;
}

std::string Num(double v) { return fmt::format("{:.17g}", v); }

}  // namespace

mjModel* LoadUrdfAsMjcf(const fs::path& urdf, const std::map<std::string, UrdfServo>& servos,
                        const std::set<std::string>& site_bodies) {
  const std::string file = urdf.string();
  TempFiles temp;

  // 1. The URDF with a MuJoCo extension keeping fixed links as bodies (unless it has its own).
  tinyxml2::XMLDocument in;
  Parse(ReadText(urdf), file, &in);
  tinyxml2::XMLElement* robot = in.RootElement();
  if (!robot || std::strcmp(robot->Name(), "robot") != 0)
    Fail({file, robot ? robot->GetLineNum() : 0, ""}, "no <robot> element (the root element is {})",
         robot ? fmt::format("<{}>", robot->Name()) : "missing");
  if (robot->NoChildren()) Fail({file, robot->GetLineNum(), "<robot>"}, "the robot has no links");
  if (!robot->FirstChildElement("mujoco")) {
    tinyxml2::XMLElement* ext = in.NewElement("mujoco");
    tinyxml2::XMLElement* compiler = ext->InsertNewChildElement("compiler");
    compiler->SetAttribute("fusestatic", "false");
    compiler->SetAttribute("discardvisual", "true");
    compiler->SetAttribute("meshdir", (fs::absolute(urdf).parent_path().string() + "/").c_str());
    robot->InsertFirstChild(ext);
  }
  const fs::path urdf_copy = temp.Make(".urdf");
  Save(in, urdf_copy);

  // 2. Load and write back as MJCF.
  char err[1024] = "";
  mjModel* m0 = mj_loadXML(urdf_copy.string().c_str(), nullptr, err, sizeof(err));
  if (!m0) Fail({file, 0, ""}, "MuJoCo cannot load the URDF: {}", err);
  const fs::path mjcf = temp.Make(".xml");
  const int saved = mj_saveLastXML(mjcf.string().c_str(), m0, err, sizeof(err));
  std::vector<std::string> hinges;
  for (int j = 0; j < m0->njnt; ++j) {
    const char* name = mj_id2name(m0, mjOBJ_JOINT, j);
    const std::string jname = name ? name : fmt::format("joint #{}", j);
    if (m0->jnt_type[j] == mjJNT_HINGE) {
      hinges.push_back(jname);
    } else {
      mj_deleteModel(m0);
      Fail({file, 0, jname}, "only revolute joints are supported in a URDF");
    }
  }
  mj_deleteModel(m0);
  if (!saved) Fail({file, 0, ""}, "MuJoCo cannot write the URDF as MJCF: {}", err);

  // 3. Complete the MJCF: defaults, option, sites, free joint, floor and light, servos.
  tinyxml2::XMLDocument xml;
  Parse(ReadText(mjcf), mjcf.string(), &xml);
  tinyxml2::XMLElement* top = xml.RootElement();
  if (!top || std::strcmp(top->Name(), "mujoco") != 0)
    Fail({file, 0, ""}, "unexpected MJCF from the URDF conversion");
  if (tinyxml2::XMLElement* d = top->FirstChildElement("default"); d && d->NoChildren())
    d->InsertNewChildElement("joint")->SetAttribute("armature", Num(kDefaultUrdfArmature).c_str());
  if (!top->FirstChildElement("option"))
    top->InsertFirstChild(xml.NewElement("option"))->ToElement()->SetAttribute("timestep", "0.001");
  tinyxml2::XMLElement* world = top->FirstChildElement("worldbody");
  if (!world) Fail({file, 0, ""}, "the URDF has no links");
  for (const std::string& name : site_bodies) {
    tinyxml2::XMLElement* body = FindNamed(world, "body", name);
    if (!body) continue;  // not a body: the loader reports the missing site
    body->InsertFirstChild(xml.NewElement("site"))->ToElement()->SetAttribute("name", name.c_str());
  }
  tinyxml2::XMLElement* root = world->FirstChildElement("body");
  if (!root) Fail({file, 0, ""}, "the URDF has no link besides the world");
  if (root->NoChildren()) Fail({file, 0, ""}, "the root link has no children");
  root->InsertFirstChild(xml.NewElement("freejoint"))->ToElement()->SetAttribute("name", "root");
  // The floor is a plane geom of the world body named "floor"; a link (body) of that name
  // does not replace it (MuJoCo names are per object type).
  if (!FindNamed(world, "geom", "floor")) {
    tinyxml2::XMLElement* floor = xml.NewElement("geom");
    floor->SetAttribute("name", "floor");
    floor->SetAttribute("type", "plane");
    floor->SetAttribute("size", "5 5 0.1");
    world->InsertFirstChild(floor);
    tinyxml2::XMLElement* light = xml.NewElement("light");
    light->SetAttribute("name", "top");
    light->SetAttribute("pos", "0 0 3");
    light->SetAttribute("dir", "0 0 -1");
    light->SetAttribute("directional", "true");
    world->InsertFirstChild(light);
  }
  tinyxml2::XMLElement* actuators = top->InsertNewChildElement("actuator");
  for (const std::string& jname : hinges) {
    auto it = servos.find(jname);
    if (it == servos.end())
      Fail({file, 0, jname},
           "revolute joint has no entry in robot.yaml limits (torque and velocity needed)");
    const UrdfServo& s = it->second;
    tinyxml2::XMLElement* g = actuators->InsertNewChildElement("general");
    g->SetAttribute("name", jname.c_str());
    g->SetAttribute("joint", jname.c_str());
    g->SetAttribute("gaintype", "fixed");
    g->SetAttribute("gainprm", Num(s.kp).c_str());
    g->SetAttribute("biastype", "affine");
    g->SetAttribute("biasprm", fmt::format("0 -{} -{}", Num(s.kp), Num(s.kv)).c_str());
    g->SetAttribute("forcelimited", "true");
    g->SetAttribute("forcerange", fmt::format("-{0} {0}", Num(s.torque_limit)).c_str());
  }
  const fs::path edited = temp.Make(".xml");
  Save(xml, edited);

  // 4. Load the completed MJCF.
  mjModel* m = mj_loadXML(edited.string().c_str(), nullptr, err, sizeof(err));
  if (!m) Fail({file, 0, ""}, "the MJCF converted from this URDF does not load: {}", err);
  return m;
}

}  // namespace wbmo::robot
