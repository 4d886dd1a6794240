// Scenes: defaults are the paper's values, every key round-trips through the printed TOML, overrides apply,
// and every kind of bad scene is refused with a message that names the file, the line and the key.

#include <gtest/gtest.h>

#include <cmath>

#include "core/contact_model.hpp"
#include "scene/scene.hpp"

namespace booming::scene {
namespace {

std::string errorOf(const std::string& text) {
  try {
    parseScene(text, "bad.toml");
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

TEST(Scene, DefaultsAreThePapersValues) {
  const Scene s;
  EXPECT_EQ(s.count, 8000);
  EXPECT_EQ(s.lx, 20.0);
  EXPECT_EQ(s.ly, 10.0);
  EXPECT_EQ(s.restitution, 0.88);
  EXPECT_EQ(s.mu, 0.5);
  EXPECT_DOUBLE_EQ(s.ktOverKn, 2.0 / 7.0);
  EXPECT_EQ(s.gammaT, 0.0);
  EXPECT_EQ(s.tiltTheta, 30.0);
  EXPECT_EQ(s.tiltTime, 50.0);
  EXPECT_EQ(s.fixGap, 0.01);
  const core::ContactParams c = s.contact();
  EXPECT_DOUBLE_EQ(c.kt, 2.0 / 7.0 * c.kn);
  // gamma_n from e_n: a head-on collision of two grains of mass 1 restitutes 0.88.
  EXPECT_NEAR(core::restitutionOf(c.kn, c.gammaN, 0.5), 0.88, 1e-12);
}

TEST(Scene, PrintedTomlReadsBackToTheSameScene) {
  Scene s;
  applyOverride(s, "contact.kn=2e6");
  applyOverride(s, "grains.sigma=0.1");
  applyOverride(s, "scene.name=demo");
  applyOverride(s, "pour.kn=2e4");
  applyOverride(s, "run.repose_angle=19.1");
  applyOverride(s, "run.theta=\"repose + 0.4\"");
  const Scene back = parseScene(toToml(s), "printed");
  EXPECT_EQ(toToml(back), toToml(s));
  EXPECT_EQ(back.kn, 2e6);
  EXPECT_EQ(back.name, "demo");
  EXPECT_NEAR(back.finalTheta(), 19.5, 1e-12);
  const std::string text = toToml(Scene{});
  for (const auto& key : allKeys()) {
    const std::string leaf = key.substr(key.find('.') + 1);
    // Every key is printed; unset optional keys as a comment.
    const bool printed = text.find("\n" + leaf + " = ") != std::string::npos ||
                         text.find("\n# " + leaf + " = ") != std::string::npos;
    EXPECT_TRUE(printed) << key;
  }
}

TEST(Scene, ThetaInDegreesOrRelativeToRepose) {
  Scene s = parseScene("[run]\ntheta = 21.5\n", "a");
  EXPECT_EQ(s.finalTheta(), 21.5);
  s = parseScene("[run]\nrepose_angle = 19.1\ntheta = \"repose + 0.9\"\n", "b");
  EXPECT_NEAR(s.finalTheta(), 20.0, 1e-12);
  s = parseScene("[run]\nrepose_angle = 19.1\ntheta = \"repose-1\"\n", "c");
  EXPECT_NEAR(s.finalTheta(), 18.1, 1e-12);
}

TEST(Scene, SofterPreparationKeepsTheRestitution) {
  Scene s;
  s.gammaN = 50.0;
  const core::ContactParams soft = s.contactAt(s.kn / 100.0);
  EXPECT_NEAR(soft.gammaN, 5.0, 1e-12);  // gamma_n ~ sqrt(kn) keeps e_n
  EXPECT_NEAR(core::restitutionOf(soft.kn, soft.gammaN, 0.5), core::restitutionOf(s.kn, 50.0, 0.5), 1e-12);
}

TEST(SceneErrors, MalformedTomlNamesTheLine) {
  const std::string e = errorOf("[contact]\nkn = 2e5\nmu = = 3\n");
  EXPECT_NE(e.find("bad.toml:3"), std::string::npos) << e;
  EXPECT_NE(e.find("malformed TOML"), std::string::npos) << e;
}

TEST(SceneErrors, UnknownKeySuggestsTheNearest) {
  const std::string e = errorOf("[contact]\nkn = 2e5\nrestitutoin = 0.9\n");
  EXPECT_NE(e.find("bad.toml:3"), std::string::npos) << e;
  EXPECT_NE(e.find("contact.restitutoin"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'contact.restitution'"), std::string::npos) << e;
  EXPECT_NE(errorOf("[contcat]\nkn = 1\n").find("unknown table [contcat]"), std::string::npos);
}

TEST(SceneErrors, WrongTypeNamesTheKey) {
  const std::string e = errorOf("[grains]\ncount = 8000.5\n");
  EXPECT_NE(e.find("bad.toml:2"), std::string::npos) << e;
  EXPECT_NE(e.find("grains.count must be an integer"), std::string::npos) << e;
  EXPECT_NE(errorOf("[contact]\nkn = \"stiff\"\n").find("contact.kn must be a number"), std::string::npos);
  EXPECT_NE(errorOf("[contact]\nlaw = \"hookean\"\n").find("is not one of"), std::string::npos);
}

TEST(SceneErrors, OutOfRangeNamesTheRange) {
  const std::string e = errorOf("[contact]\nrestitution = 1.5\n");
  EXPECT_NE(e.find("bad.toml:2"), std::string::npos) << e;
  EXPECT_NE(e.find("contact.restitution = 1.5 is out of range"), std::string::npos) << e;
  EXPECT_NE(errorOf("[integration]\ntc_over_dt = 4\n").find("integration.tc_over_dt"), std::string::npos);
  EXPECT_NE(errorOf("[contact]\nkn = -1\n").find("(0, 1e+15]"), std::string::npos);
}

TEST(SceneErrors, InconsistentCombinationsAreRefused) {
  EXPECT_NE(errorOf("[run]\ntheta = \"repose + 1\"\n").find("run.repose_angle is not set"), std::string::npos);
  EXPECT_NE(errorOf("[start]\nfrom = \"state\"\n").find("needs start.file"), std::string::npos);
  EXPECT_NE(errorOf("[contact]\nlaw = \"soft-hertz\"\n").find("needs the layer's stiffness contact.soft_kn"),
            std::string::npos);
  EXPECT_NE(errorOf("[material]\nname = \"glass\"\n").find("set contact.law = \"hertz\""), std::string::npos);
  EXPECT_NE(errorOf("[contact]\nlaw = \"hertz\"\nkn = 3e5\n[material]\nname = \"glass\"\n").find("drop one of them"),
            std::string::npos);
  EXPECT_NE(errorOf("[contact]\nlaw = \"hertz\"\n[material]\nname = \"custom\"\nyoung = 1e9\n").find("needs material.young"),
            std::string::npos);
  EXPECT_NE(errorOf("[contact]\nkn = 2e5\n[integration]\ndt = 0.002\n").find("too coarse"), std::string::npos);
  EXPECT_NE(errorOf("[pour]\nkn = 2e4\n[ramp]\ntime = 2\n").find("at least 10"), std::string::npos);
}

TEST(Scene, MaterialSetsTheHertzStiffnessAndNonlinearLawsChooseTheirStep) {
  Scene s = parseScene("[contact]\nlaw = \"hertz\"\n[material]\nname = \"glass\"\ndiameter = 200e-6\n", "t");
  EXPECT_NEAR(s.kn, booming::core::hertzStiffnessOf(booming::core::materialPreset("glass"), 200e-6, 9.81), 1e-6 * s.kn);
  // The printed scene reads back to the same stiffness (contact.kn agrees with the material).
  EXPECT_NEAR(parseScene(toToml(s), "round trip").kn, s.kn, 1e-9 * s.kn);
  applyOverride(s, "material.diameter=100e-6");
  EXPECT_NEAR(s.kn, 2.0 * booming::core::hertzStiffnessOf(booming::core::materialPreset("glass"), 200e-6, 9.81), 1e-6 * s.kn);
  EXPECT_THROW(applyOverride(s, "contact.kn=1e6"), SceneError);
  const booming::core::TimeStepChoice step = s.timeStepAt(s.kn, 1.0);
  EXPECT_NEAR(step.stepsPerCollision, 50.0, 1e-9);
  // e_n holds for an impact at contact.impact_speed.
  const booming::core::ContactParams c = s.contact();
  EXPECT_NEAR(booming::core::simulateCollision(c, 0.5, 0.25, s.impactSpeed).restitution, s.restitution, 1e-6);
  // The soft layer's own dashpot restitutes e_n for impacts within it.
  Scene soft = parseScene("[contact]\nlaw = \"soft-hertz\"\nkn = 1e9\nsoft_kn = 2e4\nsoft_overlap = 0.1\n", "t");
  EXPECT_NEAR(booming::core::simulateCollision(soft.contact(), 0.5, 0.25, 1.0).restitution, 0.88, 1e-6);
}

TEST(Scene, AccuracyPresetsSetTheTimeStepRule) {
  EXPECT_DOUBLE_EQ(parseScene("[integration]\naccuracy = \"draft\"\n", "t").tcOverDt, 20.0);
  EXPECT_DOUBLE_EQ(parseScene("[integration]\naccuracy = \"reference\"\n", "t").tcOverDt, 200.0);
  Scene s = parseScene("", "t");
  applyOverride(s, "integration.accuracy=draft");
  EXPECT_DOUBLE_EQ(s.tcOverDt, 20.0);
  EXPECT_DOUBLE_EQ(parseScene(toToml(s), "round trip").tcOverDt, 20.0);  // the printed scene reads back
  EXPECT_THROW(applyOverride(s, "integration.tc_over_dt=30"), SceneError);
  applyOverride(s, "integration.accuracy=\"\"");
  applyOverride(s, "integration.tc_over_dt=30");
  EXPECT_DOUBLE_EQ(s.tcOverDt, 30.0);
  EXPECT_NE(errorOf("[integration]\naccuracy = \"draft\"\ntc_over_dt = 30\n").find("drop one of them"), std::string::npos);
  EXPECT_NE(errorOf("[integration]\naccuracy = \"rough\"\n").find("is not one of"), std::string::npos);
}

TEST(Scene, ModesAreTypedAndSpelledOnce) {
  const Scene s = parseScene("[contact]\nlaw = \"soft-hertz\"\nkn = 1e9\nsoft_kn = 2e4\nsoft_overlap = 0.1\n"
                             "[integration]\naccuracy = \"reference\"\nenergy_audit = \"off\"\n"
                             "[start]\nfrom = \"state\"\nfile = \"x.h5\"\nstage = \"ramp\"\n",
                             "t");
  EXPECT_EQ(s.law, core::NormalLaw::SoftHertz);
  EXPECT_EQ(s.contact().law, core::NormalLaw::SoftHertz);
  EXPECT_EQ(s.accuracy, Accuracy::Reference);
  EXPECT_EQ(s.energyAudit, EnergyAudit::Off);
  EXPECT_EQ(s.from, StartFrom::State);
  EXPECT_EQ(s.startStage(), Stage::Ramp);
  // Printed by the same names, and read back.
  const std::string text = toToml(s);
  for (const char* line : {"law = \"soft-hertz\"", "accuracy = \"reference\"", "energy_audit = \"off\"",
                           "from = \"state\"", "stage = \"ramp\""}) {
    EXPECT_NE(text.find(std::string("\n") + line + "   #"), std::string::npos) << line;
  }
  EXPECT_EQ(toToml(parseScene(text, "printed")), text);
  // The defaults: Hooke, no preset (printed as ""), the audit on, a pour, the saved stage.
  const Scene d;
  EXPECT_EQ(d.law, core::NormalLaw::Hooke);
  EXPECT_FALSE(d.accuracy);
  EXPECT_EQ(d.energyAudit, EnergyAudit::On);
  EXPECT_EQ(d.from, StartFrom::Pour);
  EXPECT_FALSE(d.startStage());
  EXPECT_NE(toToml(d).find("\naccuracy = \"\"   #"), std::string::npos);
  EXPECT_EQ(toString(core::NormalLaw::Hertz), "hertz");
  EXPECT_EQ(toString(StartFrom::LammpsData), "lammps-data");
  EXPECT_EQ(toString(Stage::Done), "done");
  for (const Stage st : {Stage::Pour, Stage::Tilt, Stage::Ramp, Stage::Run, Stage::Done}) {
    EXPECT_EQ(parseStage(toString(st)), st);
  }
  EXPECT_THROW(parseStage("settle"), SceneError);
  // Unknown names are refused as before, listing the choices.
  EXPECT_NE(errorOf("[integration]\nenergy_audit = \"yes\"\n").find("integration.energy_audit = \"yes\" is not one of \"on\", \"off\""),
            std::string::npos);
  EXPECT_NE(errorOf("[start]\nfrom = \"file\"\n").find("is not one of \"pour\", \"lammps-data\", \"state\""),
            std::string::npos);
  EXPECT_NE(errorOf("[start]\nstage = \"done\"\n").find("is not one of \"\", \"pour\", \"tilt\", \"ramp\", \"run\""),
            std::string::npos);
}

TEST(SceneErrors, BadOverrideNamesTheAssignment) {
  Scene s;
  try {
    applyOverride(s, "contact.kk=3");
    FAIL() << "no error";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("--set contact.kk=3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("did you mean 'contact.kn'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(applyOverride(s, "contact.kn"), SceneError);
  EXPECT_THROW(applyOverride(s, "contact.kn=abc"), SceneError);
}

TEST(Scene, SweepExpandsIntoOneRunPerValue) {
  const Scene s = parseScene("[scene]\nname = \"sw\"\n[sweep]\nkey = \"contact.kn\"\nvalues = [2e4, 2e5]\n", "sweep");
  const auto runs = expandSweep(s);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].scene.kn, 2e4);
  EXPECT_EQ(runs[1].scene.kn, 2e5);
  EXPECT_EQ(runs[0].folder, "kn-20000");
  EXPECT_TRUE(runs[1].scene.sweepValues.empty());
  EXPECT_NE(errorOf("[sweep]\nkey = \"contact.law\"\nvalues = [1]\n").find("not a numeric scene key"), std::string::npos);
  EXPECT_NE(errorOf("[sweep]\nkey = \"contact.restitution\"\nvalues = [0.5, 2]\n").find("out of range"),
            std::string::npos);
}

TEST(Scene, ShippedScenesAllParse) {
  const auto names = shippedScenes();
  for (const char* required : {"teaching-demo", "silbert-oscillation", "static-bed", "stiffness-sweep",
                               "depth-sweep", "polydisperse", "lammps-chute"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), required), names.end()) << required;
  }
  for (const auto& name : names) {
    EXPECT_NO_THROW(loadScene(resolveScenePath(name))) << name;
  }
}

}  // namespace
}  // namespace booming::scene
