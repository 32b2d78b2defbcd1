// corpus_test.cpp — the built-in corpus: valid, unique names, at least 200
// tests at the defaults with every group present, every scene loads, and
// the random generator: a test is the same whatever N, seeds differ.
#include "suite/corpus.h"

#include <map>
#include <set>

#include <gtest/gtest.h>

#include "scenes/scene_file.h"
#include "suite/random_scenes.h"

namespace {

using namespace tessera::suite;

TEST(SuiteNames, Validation) {
  EXPECT_TRUE(isValidTestName("lighting.spot.edge.phong"));
  EXPECT_TRUE(isValidTestName("random.s42.0017"));
  std::string why;
  for (const char* bad : {"", "scene", "a..b", "scene..x", ".scene.x", "scene.x.", "Scene.x", "scene.X", "scene.x;y",
                          "scene.x y", "scene.a-b", "paint.x", "scene.a.b.c.d.e.f.g.h"}) {
    EXPECT_FALSE(isValidTestName(bad, &why)) << bad;
    EXPECT_FALSE(why.empty()) << bad;
  }
  EXPECT_FALSE(isValidTestName("scene." + std::string(123, 'a')));  // 129 bytes
  EXPECT_TRUE(isValidTestName("scene." + std::string(122, 'a')));   // 128 bytes
  EXPECT_EQ(nameSegment("sphere-256x512-Flat.constant"), "sphere_256x512_flat_constant");
}

TEST(SuiteCorpus, AtLeast200ValidUniqueSortedNamesInEveryGroup) {
  const std::vector<TestSpec> corpus = builtinCorpus({});
  EXPECT_GE(corpus.size(), 200u);
  std::set<std::string> names;
  std::map<std::string, int> groups;
  for (std::size_t i = 0; i < corpus.size(); ++i) {
    std::string why;
    EXPECT_TRUE(isValidTestName(corpus[i].name, &why)) << corpus[i].name << ": " << why;
    EXPECT_TRUE(names.insert(corpus[i].name).second) << corpus[i].name;
    if (i > 0) {
      EXPECT_LT(corpus[i - 1].name, corpus[i].name);
    }
    EXPECT_EQ(corpus[i].group, corpus[i].name.substr(0, corpus[i].name.find('.')));
    ++groups[corpus[i].group];
  }
  EXPECT_EQ(groups["scene"], 20);
  EXPECT_EQ(groups["lighting"], 56);
  EXPECT_EQ(groups["stiff"], 40);
  EXPECT_EQ(groups["depth"], 29);
  EXPECT_EQ(groups["raster"], 6);
  EXPECT_EQ(groups["random"], 64);
  for (const char* name : {"scene.bunny", "scene.bench.layers8_front_to_back", "lighting.spot.edge.phong",
                           "lighting.directional.camera.flat_constant", "stiff.close_light.gouraud",
                           "depth.zero_one.reversed.near_1e_4_far_1e6", "depth.minus_one_one.standard.multi_object",
                           "raster.cull.front.mirrored", "random.s42.0063"}) {
    EXPECT_TRUE(names.count(name)) << name;
  }
  EXPECT_FALSE(names.count("scene.bench.sphere_4m_gouraud"));
  EXPECT_FALSE(names.count("random.s42.0064"));
}

TEST(SuiteCorpus, EveryBuiltSceneLoads) {
  for (auto part : {lightingTests(), stiffTests(), depthTests()}) {
    for (const TestSpec& t : part) {
      EXPECT_NO_THROW((void)tessera::scenes::parseScene(t.sceneJson, t.name + ".json")) << t.name;
    }
  }
}

TEST(SuiteRandom, SameTestWhateverNAndSeedsDiffer) {
  const std::vector<TestSpec> ten = randomTests(42, 10), all = randomTests(42, 64);
  ASSERT_EQ(ten.size(), 10u);
  ASSERT_EQ(all.size(), 64u);
  for (std::size_t i = 0; i < ten.size(); ++i) {
    EXPECT_EQ(ten[i].name, all[i].name);
    EXPECT_EQ(ten[i].sceneJson, all[i].sceneJson) << ten[i].name;
  }
  EXPECT_EQ(randomSceneJson(42, 17), all[17].sceneJson);
  const std::vector<TestSpec> other = randomTests(43, 10);
  int differ = 0;
  std::set<std::string> distinct;
  for (std::size_t i = 0; i < ten.size(); ++i) {
    differ += other[i].sceneJson != ten[i].sceneJson;
    distinct.insert(ten[i].sceneJson);
  }
  EXPECT_EQ(differ, 10);
  EXPECT_EQ(distinct.size(), 10u);
  EXPECT_EQ(other[3].name, "random.s43.0003");
  for (const TestSpec& t : all) EXPECT_NO_THROW((void)tessera::scenes::parseScene(t.sceneJson, "r.json")) << t.name;
}

// SplitMix64's first outputs from seed 0 (the published reference values
// of Vigna's splitmix64.c), so the stream is pinned across compilers.
TEST(SuiteRandom, SplitMix64ReferenceOutputs) {
  SplitMix64 r(0);
  EXPECT_EQ(r.next(), 0xe220a8397b1dcdafULL);
  EXPECT_EQ(r.next(), 0x6e789e6aa1b965f4ULL);
  EXPECT_EQ(r.next(), 0x06c45d188009454fULL);
  SplitMix64 bounded(7);
  for (int i = 0; i < 1000; ++i) {
    const int v = bounded.range(-3, 5);
    EXPECT_GE(v, -3);
    EXPECT_LE(v, 5);
  }
}

}  // namespace
