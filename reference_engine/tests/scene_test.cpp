// Bad scenes give one clear line naming the file, the field, the value and the valid range.
#include "reference_engine/errors.hpp"
#include "reference_engine/scene.hpp"

#include <gtest/gtest.h>

namespace gfdr {
namespace {

const std::string good = R"(
[system]
particles = 100
width = 10.0
gravity = 0.1
[run]
duration = 10.0
)";

std::string error_of(const std::string& text, const std::vector<SceneOverride>& overrides = {}) {
    try {
        parse_scene(text, "bad.toml", overrides);
    } catch (const ConfigError& error) {
        return error.what();
    }
    return "";
}

void expect_error(const std::string& text, const std::vector<std::string>& fragments,
                  const std::vector<SceneOverride>& overrides = {}) {
    const std::string message = error_of(text, overrides);
    ASSERT_FALSE(message.empty()) << "accepted:\n" << text;
    EXPECT_EQ(message.find('\n'), std::string::npos) << "more than one line: " << message;
    EXPECT_EQ(message.rfind("bad.toml", 0), 0u) << message;
    for (const auto& fragment : fragments)
        EXPECT_NE(message.find(fragment), std::string::npos)
            << "'" << fragment << "' not in: " << message;
}

TEST(Scene, GoodSceneParses) {
    const Scene scene = parse_scene(good, "good.toml");
    EXPECT_EQ(scene.particles, 100);
    EXPECT_EQ(scene.restitution, 1.0);
    EXPECT_EQ(scene.tc_model_time, 1e-5);
}

TEST(Scene, MalformedToml) {
    expect_error("[system\nparticles = 1", {"malformed TOML", ":1:"});
}
TEST(Scene, UnknownKey) {
    expect_error(good + "sede = 3\n", {"run.sede", "unknown key"});
}
TEST(Scene, UnknownTable) {
    expect_error(good + "[sytem]\nx = 1\n", {"sytem", "unknown table"});
}
TEST(Scene, WrongType) {
    expect_error(good, {"system.particles", "\"many\"", "integer"},
                 {{"system.particles", "\"many\""}});
}
TEST(Scene, RestitutionOutOfRange) {
    expect_error(good, {"system.restitution", "1.5", "(0, 1]"}, {{"system.restitution", "1.5"}});
    expect_error(good, {"system.restitution", "0", "(0, 1]"}, {{"system.restitution", "0.0"}});
}
TEST(Scene, NanInfNegative) {
    expect_error(good, {"system.gravity", "nan"}, {{"system.gravity", "nan"}});
    expect_error(good, {"run.duration", "inf"}, {{"run.duration", "inf"}});
    expect_error(good, {"system.wall_temperature", "-1"}, {{"system.wall_temperature", "-1.0"}});
}
TEST(Scene, TooNarrowForCellList) {
    expect_error(good, {"system.width", "3", "[4, 10000000]"}, {{"system.width", "3.0"}});
    expect_error(good, {"system.width", "8", "4 cells"},
                 {{"system.width", "8.0"}, {"numerics.cell_size", "2.5"}});
}
TEST(Scene, CellSizeZeroOrAtLeastOneDisk) {
    for (const char* bad : {"0.5", "-1.5"})
        expect_error(good, {"numerics.cell_size", bad, "0 (automatic) or [1, 1e6]"},
                     {{"numerics.cell_size", bad}});
    expect_error(good, {"numerics.cell_size", "\"big\"", "0 (automatic) or [1, 1e6]"},
                 {{"numerics.cell_size", "\"big\""}});
}

// The automatic cell size (numerics.cell_size = 0, the default) follows the rule of
// docs/performance.md, measured by bench_events; explicit sizes are kept.
TEST(Scene, AutomaticCellSize) {
    auto parse = [](const std::string& text, const std::vector<SceneOverride>& overrides = {}) {
        return parse_scene(text, "auto.toml", overrides);
    };
    const std::string box = "[system]\nparticles = 5000\nwidth = 100.0\ngravity = 0.0\n"
                            "bottom_wall = \"elastic\"\n[run]\nduration = 1.0\n";
    const Scene dilute_box = parse(box, {{"system.top_wall_height", "785.3981633974483"}});
    EXPECT_EQ(dilute_box.cell_size, 0.0);
    EXPECT_NEAR(expected_area_fraction(dilute_box), 0.05, 1e-12);
    EXPECT_EQ(cell_size_for(dilute_box), 2.0);
    // Area fraction 0.08: between the two thresholds.
    const Scene between = parse(box, {{"system.top_wall_height", "490.8738521234052"}});
    EXPECT_NEAR(expected_area_fraction(between), 0.08, 1e-12);
    EXPECT_EQ(cell_size_for(between), 1.5);
    EXPECT_EQ(cell_size_for(parse(box, {{"system.top_wall_height", "78.53981633974483"}})), 1.0);
    EXPECT_EQ(cell_size_for(parse(box, {{"system.top_wall_height", "785.3981633974483"},
                                        {"numerics.cell_size", "1.0"}})),
              1.0);

    // The paper's r = 1 column: measured mean area fraction 0.142 (benchmarks/README.md),
    // fastest with cells of 1 sigma.
    const std::string column = "[system]\nparticles = 5000\nwidth = 100.0\ngravity = 0.01\n"
                               "[run]\nduration = 1.0\n";
    EXPECT_NEAR(expected_area_fraction(parse(column)), 0.142, 0.01);
    EXPECT_EQ(cell_size_for(parse(column)), 1.0);
    EXPECT_EQ(cell_size_for(parse(column, {{"system.gravity", "0.001"}})), 2.0);
    EXPECT_EQ(
        cell_size_for(parse(column, {{"system.gravity", "0.001"}, {"system.restitution", "0.99"}})),
        1.0);
    // Heated inelastic columns at the paper's N_z = 50, g = 1e-3: at the granular temperature
    // of the paper's fit (K = 0.378 at r = 0.999, 0.227 at 0.998) r = 0.999 is dilute enough
    // for 2 sigma and 0.998 for 1.5, each measured fastest (bench_events, docs/performance.md,
    // "The automatic cell size"); r = 0.996 stays at 1. Not heated (elastic bottom) or closed: 1
    // sigma.
    auto paper = [&](const char* restitution, const std::vector<SceneOverride>& more = {}) {
        std::vector<SceneOverride> overrides{{"system.gravity", "0.001"},
                                             {"system.restitution", restitution}};
        overrides.insert(overrides.end(), more.begin(), more.end()); // later ones win
        return parse(column, overrides);
    };
    EXPECT_NEAR(expected_area_fraction(paper("0.999")), 0.046, 0.002);
    EXPECT_NEAR(expected_area_fraction(paper("0.998")), 0.071, 0.002);
    EXPECT_NEAR(expected_area_fraction(paper("0.996")), 0.107, 0.002);
    EXPECT_EQ(cell_size_for(paper("0.999")), 2.0);
    EXPECT_EQ(cell_size_for(paper("0.998")), 1.5);
    EXPECT_EQ(cell_size_for(paper("0.996")), 1.0);
    // r = 0.992 at g = 5e-4 (Fig. 4): estimate 0.093, but a clustered column (Lambda = 5.6 > 3)
    // and measured fastest at 1; r = 0.999 there is not clustered (Lambda = 2.0): 2 sigma.
    EXPECT_NEAR(expected_area_fraction(paper("0.992", {{"system.gravity", "5e-4"}})), 0.093, 0.002);
    EXPECT_EQ(cell_size_for(paper("0.992", {{"system.gravity", "5e-4"}})), 1.0);
    EXPECT_EQ(cell_size_for(paper("0.999", {{"system.gravity", "5e-4"}})), 2.0);
    EXPECT_EQ(cell_size_for(paper("0.999", {{"system.bottom_wall", "elastic"}})), 1.0);
    EXPECT_EQ(cell_size_for(paper("0.999", {{"system.top_wall_height", "5000.0"}})), 1.0);
    // r -> 1: the fit's temperature is capped at the wall's, the elastic column's estimate.
    EXPECT_EQ(expected_area_fraction(paper("0.99999")),
              expected_area_fraction(parse(column, {{"system.gravity", "0.001"}})));
    // Dilute, but 4 cells of 1.5 do not fit across; 4 of 1.5 but not of 2.
    const Scene narrow = parse(column, {{"system.width", "5.0"}, {"system.particles", "50"}});
    EXPECT_LT(expected_area_fraction(narrow), automatic_coarse_cell_threshold);
    EXPECT_EQ(cell_size_for(narrow), 1.0);
    const Scene less_narrow = parse(column, {{"system.width", "7.0"}, {"system.particles", "70"}});
    EXPECT_LT(expected_area_fraction(less_narrow), automatic_coarse_cell_threshold);
    EXPECT_EQ(cell_size_for(less_narrow), 1.5);

    // scene_to_toml keeps "automatic" (0), not the size it resolves to.
    const Scene back = parse(scene_to_toml(parse(column)));
    EXPECT_EQ(back.cell_size, 0.0);
}

TEST(Scene, ZeroGravityNeedsTopWall) {
    expect_error(good, {"system.gravity", "top wall"}, {{"system.gravity", "0.0"}});
}
TEST(Scene, TooManyDisksForBox) {
    expect_error(good, {"system.particles", "too many disks"},
                 {{"system.top_wall_height", "5.0"}, {"system.particles", "1000"}});
}
TEST(Scene, MissingRequiredField) {
    expect_error("[system]\nparticles = 3\nwidth = 10.0\ngravity = 1.0\n",
                 {"run.duration", "required"});
}
TEST(Scene, GravityStepBeyondRun) {
    expect_error(good + "[gravity_step]\ntime = 20.0\ndelta = 0.01\n", {"gravity_step.time", "20"});
    expect_error(good + "[gravity_step]\ntime = 2.0\ndelta = -0.5\n",
                 {"gravity_step.delta", "-0.5"});
}
TEST(Scene, BadOverrideSyntax) {
    EXPECT_THROW(parse_override("no_equals_sign"), ConfigError);
    expect_error(good, {"--set", "TABLE.KEY"}, {{"restitution", "0.5"}});
}
TEST(Scene, BottomWallKind) {
    expect_error(good, {"system.bottom_wall", "\"sticky\""}, {{"system.bottom_wall", "sticky"}});
    EXPECT_EQ(parse_scene(good, "ok", {{"system.bottom_wall", "elastic"}}).bottom_wall,
              BottomWall::elastic);
}

} // namespace
} // namespace gfdr
