#include "bench_robots.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "orthodyn/joints/registry.h"

namespace orthodyn::bench {
namespace {

class Scratch {
 public:
  Scratch() {
    std::string pattern =
        (std::filesystem::temp_directory_path() / "orthodyn-bench-XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) {
      throw std::runtime_error("orthodyn-bench: cannot create a scratch directory " + pattern);
    }
    path_ = pattern;
  }
  ~Scratch() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// chain10: ten uniform rods (0.2 kg, 0.1 m long, radius 0.01 m) hanging from revolute joints
// whose axes alternate between x and y, so that the motion is spatial (RevoluteChain of
// orthodyn_bench.cc as a URDF, with a rod's inertia about its own axis instead of 1e-5).
std::string Chain10Urdf() {
  const double m = 0.2, L = 0.1, r = 0.01;
  const double transverse = m * (3 * r * r + L * L) / 12, axial = m * r * r / 2;
  std::ostringstream xml;
  xml.precision(17);
  xml << "<?xml version=\"1.0\"?>\n<robot name=\"chain10\">\n  <link name=\"base\"/>\n";
  for (int i = 0; i < 10; ++i) {
    const std::string link = "link" + std::to_string(i);
    const std::string parent = i == 0 ? "base" : "link" + std::to_string(i - 1);
    xml << "  <link name=\"" << link << "\">\n"
        << "    <inertial>\n"
        << "      <origin xyz=\"0 0 " << -L / 2 << "\"/>\n"
        << "      <mass value=\"" << m << "\"/>\n"
        << "      <inertia ixx=\"" << transverse << "\" ixy=\"0\" ixz=\"0\" iyy=\"" << transverse
        << "\" iyz=\"0\" izz=\"" << axial << "\"/>\n"
        << "    </inertial>\n"
        << "  </link>\n"
        << "  <joint name=\"j" << i << "\" type=\"revolute\">\n"
        << "    <parent link=\"" << parent << "\"/>\n"
        << "    <child link=\"" << link << "\"/>\n"
        << "    <origin xyz=\"0 0 " << (i == 0 ? 0.0 : -L) << "\"/>\n"
        << "    <axis xyz=\"" << (i % 2 == 0 ? "1 0 0" : "0 1 0") << "\"/>\n"
        << "    <limit lower=\"-3.14159\" upper=\"3.14159\" effort=\"100\" velocity=\"10\"/>\n"
        << "  </joint>\n";
  }
  xml << "</robot>\n";
  return xml.str();
}

bool EndsTagName(char c) {
  return std::isspace(static_cast<unsigned char>(c)) || c == '>' || c == '/';
}

}  // namespace

const std::filesystem::path& ScratchDirectory() {
  static const Scratch scratch;
  return scratch.path();
}

std::string ReadText(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("orthodyn-bench: cannot read " + path.string());
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string EraseElements(std::string xml, std::string_view tag) {
  const std::string open = "<" + std::string(tag);
  const std::string close = "</" + std::string(tag) + ">";
  size_t at = 0;
  while ((at = xml.find(open, at)) != std::string::npos) {
    const size_t name_end = at + open.size();
    if (name_end >= xml.size() || !EndsTagName(xml[name_end])) {
      at = name_end;
      continue;
    }
    const size_t gt = xml.find('>', name_end);
    if (gt == std::string::npos) break;
    size_t end = gt + 1;
    if (xml[gt - 1] != '/') {
      const size_t closing = xml.find(close, gt);
      if (closing == std::string::npos) break;
      end = closing + close.size();
    }
    xml.erase(at, end - at);
  }
  return xml;
}

std::vector<RobotCase> FindRobots() {
  std::vector<RobotCase> robots;
  for (const char* folder : {ORTHODYN_SHARED_ROBOTS_DIR, ORTHODYN_BUNDLED_ROBOTS_DIR}) {
    std::error_code error;
    for (const auto& entry : std::filesystem::directory_iterator(folder, error)) {
      if (entry.path().extension() == ".urdf") {
        robots.push_back({entry.path(), entry.path().stem().string()});
      }
    }
  }
  const std::filesystem::path chain = ScratchDirectory() / "chain10.urdf";
  std::ofstream(chain) << Chain10Urdf();
  if (!std::filesystem::exists(chain)) {
    throw std::runtime_error("orthodyn-bench: cannot write " + chain.string());
  }
  robots.push_back({chain, "chain10"});
  std::sort(robots.begin(), robots.end(),
            [](const RobotCase& a, const RobotCase& b) { return a.name < b.name; });
  return robots;
}

std::string CommonUrdf(const RobotCase& c) { return EraseElements(ReadText(c.path), "mimic"); }

Robot LoadRobot(const RobotCase& c) {
  const JointRegistry registry = JointRegistry::WithBuiltins();
  RobotOptions options;
  options.urdf.floating_base = false;
  return Robot(LoadUrdfString(CommonUrdf(c), registry, options.urdf, c.path.string()),
               options.rattle);
}

void RandomInputs(const Robot& robot, Eigen::VectorXd* q, Eigen::VectorXd* v,
                  Eigen::VectorXd* tau) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n = robot.num_positions();
  q->resize(n);
  v->resize(n);
  tau->resize(n);
  for (int k = 0; k < n; ++k) {
    (*q)(k) = 0.5 * u(rng);
    (*v)(k) = u(rng);
    (*tau)(k) = u(rng);
    if (robot.joint_names()[static_cast<size_t>(k)].find("finger") != std::string::npos) {
      (*q)(k) = 0.02;
    }
  }
}

}  // namespace orthodyn::bench
