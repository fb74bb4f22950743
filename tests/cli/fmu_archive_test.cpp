// The FMU archive: modelDescription.xml (well-formed, unique value references, the
// variables' names and attributes), the ZIP container, the exported symbols, the CLI.
#include <gtest/gtest.h>

#include <regex>
#include <set>

#include "cli_support.hpp"
#include "hrimpact/data/params_io.hpp"
#include "hrimpact/fmu/fmu.hpp"
#include "hrimpact/util/error.hpp"
#include "util/zip_store.hpp"

namespace hrimpact {
namespace {

using testing::RunCli;
using testing::TempDir;

std::vector<std::string> Names(const std::string& xml, const std::string& causality) {
  std::vector<std::string> out;
  const std::regex var("<ScalarVariable name=\"([^\"]+)\"[^>]*causality=\"" + causality + "\"");
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), var); it != std::sregex_iterator();
       ++it)
    out.push_back((*it)[1]);
  return out;
}

TEST(FmuArchive, ModelDescriptionHasTheExactVariables) {
  FmuConfig c;
  c.params = ModelParams(ModelKind::kHuman);
  c.motion = FmuMotion::kReactive;
  const std::string xml = ModelDescriptionXml(c);
  using V = std::vector<std::string>;
  EXPECT_EQ(Names(xml, "output"), (V{"force", "render_force", "x", "disp", "vel", "phi1", "omega1",
                                     "phi2", "omega2", "peak_force", "max_disp", "t_detect",
                                     "t_stop", "mode1", "mode2", "status", "s", "v"}));
  EXPECT_EQ(Names(xml, "parameter"), (V{"speed",        "detect_force",
                                        "latency",      "brake",
                                        "after",        "retract_speed",
                                        "m1",           "l1",
                                        "r1",           "m2",
                                        "l2",           "r2",
                                        "phi0",         "r",
                                        "Kr",           "br",
                                        "b1",           "b2",
                                        "K1",           "K2",
                                        "haptic_scale", "force_max",
                                        "rtol",         "contact"}));
  EXPECT_TRUE(Names(xml, "input").empty());

  c.params = ModelParams(ModelKind::kPmla);
  c.motion = FmuMotion::kDriven;
  const std::string driven = ModelDescriptionXml(c);
  EXPECT_EQ(Names(driven, "input"), (V{"s", "v"}));
  EXPECT_EQ(Names(driven, "output"), (V{"force", "render_force", "x", "disp", "vel", "phi", "omega",
                                        "peak_force", "max_disp", "mode", "status"}));
  // Inputs have a start value and no initial attribute; parameters are exact; outputs
  // calculated (FMI 2.0 §2.2.7).
  EXPECT_TRUE(std::regex_search(driven, std::regex("name=\"s\"[^>]*causality=\"input\" "
                                                   "variability=\"continuous\">\\s*<Real "
                                                   "unit=\"m\" min=\"-1\" max=\"1\" "
                                                   "start=\"0\"/>")));
  EXPECT_TRUE(std::regex_search(driven, std::regex("name=\"Kr\"[^>]*causality=\"parameter\" "
                                                   "variability=\"fixed\" initial=\"exact\">"
                                                   "\\s*<Real unit=\"N/m\" min=\"0\" "
                                                   "start=\"5000\"/>")));
  EXPECT_TRUE(std::regex_search(driven, std::regex("name=\"mode\"[^>]*causality=\"output\" "
                                                   "variability=\"discrete\" "
                                                   "initial=\"calculated\">\\s*<Integer/>")));
  EXPECT_NE(driven.find("<Unit name=\"N.m.s/rad\"><BaseUnit kg=\"1\" m=\"2\" s=\"-1\" "
                        "rad=\"-1\"/></Unit>"),
            std::string::npos);
  EXPECT_NE(driven.find("canGetAndSetFMUstate=\"true\""), std::string::npos);
  EXPECT_NE(driven.find("needsExecutionTool=\"false\""), std::string::npos);
}

TEST(FmuArchive, GuidIsStableAndFollowsTheParameters) {
  FmuConfig a, b;
  EXPECT_EQ(FmuGuid(a), FmuGuid(b));
  EXPECT_TRUE(
      std::regex_match(FmuGuid(a), std::regex("\\{[0-9a-f]{8}(-[0-9a-f]{4}){3}-[0-9a-f]{12}\\}")));
  b.params.Set("Kr", 5000.5);
  EXPECT_NE(FmuGuid(a), FmuGuid(b));
  b = a;
  b.contact = Contact::kUnilateral;
  EXPECT_NE(FmuGuid(a), FmuGuid(b));
  b = a;
  b.motion = FmuMotion::kDriven;
  EXPECT_NE(FmuGuid(a), FmuGuid(b));
}

TEST(FmuArchive, Crc32MatchesTheStandardCheckValue) {
  EXPECT_EQ(Crc32("123456789"), 0xCBF43926U);  // the CRC-32/ISO-HDLC check value
  EXPECT_EQ(Crc32(""), 0U);
}

TEST(FmuArchive, CliWritesAWellFormedFmuThatUnzipAccepts) {
  const auto dir = TempDir("fmu_archive");
  for (const std::string args : {"--model pmla --motion driven --contact unilateral",
                                 "--model human --motion decel --depth 20mm --decel 3",
                                 "--model pmla --motion reactive --speed 0.3 --detect-force 40N "
                                 "--latency 0.005 --brake 5"}) {
    SCOPED_TRACE(args);
    const auto fmu = dir / "m.fmu";
    const auto r = RunCli("fmu " + args + " --out " + fmu.string());
    ASSERT_EQ(r.code, 0) << r.err;
    const auto x = dir / "x";
    std::filesystem::remove_all(x);
    ASSERT_EQ(std::system(("unzip -tq " + fmu.string() + " >/dev/null").c_str()), 0);
    ASSERT_EQ(std::system(("unzip -q " + fmu.string() + " -d " + x.string()).c_str()), 0);
    const auto xml = (x / "modelDescription.xml").string();
    ASSERT_EQ(std::system(("xmllint --noout " + xml).c_str()), 0);
    // Unique value references (xmllint pulls them out; sort | uniq -d prints repeats).
    const std::string dup = "xmllint --xpath '//ScalarVariable/@valueReference' " + xml +
                            " | tr ' ' '\\n' | grep . | sort | uniq -d | wc -l";
    FILE* p = popen(dup.c_str(), "r");
    char buf[32] = {};
    ASSERT_TRUE(p && std::fgets(buf, sizeof buf, p));
    pclose(p);
    EXPECT_EQ(std::string(buf), "0\n");
    EXPECT_TRUE(std::filesystem::exists(x / "resources" / "params.toml"));
    EXPECT_TRUE(std::filesystem::exists(x / "resources" / "fmu.toml"));
    // The resources give back the configuration the GUID was made from.
    const FmuConfig back = LoadFmuResources((x / "resources").string());
    std::ifstream in(xml);
    std::stringstream ss;
    ss << in.rdbuf();
    EXPECT_NE(ss.str().find("guid=\"" + FmuGuid(back) + "\""), std::string::npos);
    const std::string so =
        (x / "binaries" / "linux64" / (FmuModelIdentifier(back) + ".so")).string();
    ASSERT_TRUE(std::filesystem::exists(so));
    // Only the FMI functions are exported.
    const std::string others =
        "nm -D --defined-only " + so + " | awk '{print $3}' | grep -v '^fmi2' | wc -l";
    p = popen(others.c_str(), "r");
    ASSERT_TRUE(p && std::fgets(buf, sizeof buf, p));
    pclose(p);
    EXPECT_EQ(std::string(buf), "0\n");
  }
}

// The resources' settings pass the variables' bounded checks, named by file:line:col.
TEST(FmuArchive, ResourcesOutsideTheVariablesRangesAreRefused) {
  const auto dir = TempDir("fmu_resources");
  FmuConfig c;
  c.motion = FmuMotion::kReactive;
  testing::WriteText(dir / "params.toml", FormatParamFile(c.params));
  for (auto [line, message] :
       {std::pair{"speed = 20.0", "fmu.toml:3:9: speed = 20 is above its max 10"},
        {"contact = 0.5", "fmu.toml:3:11: contact = 0.5 is not a whole number"},
        {"latency = -1.0", "fmu.toml:3:11: latency = -1 is below its min 0"}}) {
    testing::WriteText(dir / "fmu.toml",
                       std::string("model = \"pmla\"\nmotion = \"reactive\"\n") + line + "\n");
    try {
      LoadFmuResources(dir.string());
      ADD_FAILURE() << line << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  }
}

TEST(FmuArchive, CliRefusesBadFlagsWithoutWritingAFile) {
  const auto dir = TempDir("fmu_bad");
  const auto out = (dir / "m.fmu").string();
  struct Case {
    std::string args, message;
  };
  for (const Case& c : std::vector<Case>{
           {"--model pmla --motion bogus", "--motion: unknown motion 'bogus'"},
           {"--model pmla --motion driven --depth 20mm", "a flag of another motion"},
           {"--model pmla --depth 20mm --decel 3 --set Kr=-5", "Kr"},
           {"--model pmla --haptic-scale 2", "--haptic-scale: must be in (0, 1] (got 2)"},
           {"--model pmla --motion reactive --latency -1", "--latency"},
           // A built-in motion's parameters have no defaults: every missing flag named.
           {"--model pmla --motion reactive",
            "--motion reactive: missing --speed, --detect-force, --brake"},
           {"--model pmla --motion reactive --speed 0.3 --after retract",
            "--motion reactive: missing --detect-force, --brake, --retract-speed"},
           {"--model human", "--motion decel: missing --decel, --depth (or --speed)"},
           {"--model human --decel 3", "--motion decel: missing --depth (or --speed)"},
       }) {
    const auto r = RunCli("fmu " + c.args + " --out " + out);
    EXPECT_EQ(r.code, 2) << c.args;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << c.args;
  }
  const auto r =
      RunCli("fmu --model pmla --depth 20mm --decel 3 --out " + (dir / "m.zip").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("must end in .fmu"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace hrimpact
