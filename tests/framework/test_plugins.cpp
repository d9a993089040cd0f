// The dlopen boundary: every way a library can be wrong is a clear error naming the file, never a crash.
#include <gmock/gmock.h>

#include "test_util.hpp"

namespace pipekit::engine::test {
namespace {

using ::testing::HasSubstr;

std::string load_dir_errors(const std::string& sub) {
  PluginRegistry r;
  Diagnostics d;
  r.load_default_paths(d);
  EXPECT_FALSE(d.has_errors()) << d.str();
  r.load_directory(std::string(PIPEKIT_TEST_PLUGIN_DIR) + "/" + sub, SourceLocation{"p.yaml", 2, 15}, d);
  EXPECT_TRUE(d.has_errors()) << "expected " << sub << " to be refused";
  return d.str();
}

TEST(Plugins, FindsCorePluginBesideTheLibraryWithNoEnvironment) {
  PluginRegistry r;
  Diagnostics d;
  r.load_default_paths(d);
  EXPECT_FALSE(d.has_errors()) << d.str();
  for (const char* t : {"counter_source", "image_source", "passthrough", "null_sink", "image_writer"})
    EXPECT_NE(r.find_node(t), nullptr) << t;
}

TEST(Plugins, RefusesLibraryThatIsNotAPlugin) {
  EXPECT_THAT(load_dir_errors("not_a_plugin"),
              HasSubstr("p.yaml:2:15: error: cannot load plugin '" PIPEKIT_TEST_PLUGIN_DIR
                        "/not_a_plugin/libnot_a_plugin.so': not a pipekit plugin (it does not export 'pipekit_plugin')"));
}

TEST(Plugins, RefusesOtherAbiVersionBeforeCallingIt) {
  // The bad plugin's register_types aborts: reaching it would kill the test.
  EXPECT_THAT(load_dir_errors("bad_abi"),
              HasSubstr("libpipekit_bad_abi.so': built against pipekit ABI version " +
                        std::to_string(PIPEKIT_ABI_VERSION + 41) + ", but this pipe-run has ABI version " +
                        std::to_string(PIPEKIT_ABI_VERSION) + "; rebuild the plugin against this SDK"));
}

TEST(Plugins, RefusesLibraryWithMissingSymbol) {
  EXPECT_THAT(load_dir_errors("undefined_symbol"), HasSubstr("undefined symbol: pipekit_test_symbol_that_does_not_exist"));
  EXPECT_THAT(load_dir_errors("undefined_symbol"), HasSubstr("cannot load plugin '"));
}

TEST(Plugins, RefusesCorruptFile) {
  TempDir dir;
  dir.write("libpipekit_corrupt.so", "\x7f" "ELF this is not really an ELF file");
  PluginRegistry r;
  Diagnostics d;
  r.load_directory(dir.path.string(), {}, d);
  EXPECT_THAT(d.str(), HasSubstr("error: cannot load plugin '" + (dir.path / "libpipekit_corrupt.so").string() + "': "));
}

TEST(Plugins, RefusesDuplicateTypeNamingBothFiles) {
  const std::string e = load_dir_errors("duplicate_type");
  EXPECT_THAT(e, HasSubstr("libpipekit_duplicate_type.so': node type 'passthrough' is already registered by '"));
  EXPECT_THAT(e, HasSubstr("libpipekit_core.so'"));
}

TEST(Plugins, ContainsExceptionThrownWhileRegistering) {
  EXPECT_THAT(load_dir_errors("throws_on_register"),
              HasSubstr("libpipekit_throws_on_register.so': registering its types failed: no licence for this cell"));
}

TEST(Plugins, RefusedLibraryLeavesNoTypesBehind) {
  PluginRegistry r;
  Diagnostics d;
  r.load_directory(std::string(PIPEKIT_TEST_PLUGIN_DIR) + "/undefined_symbol", {}, d);
  EXPECT_EQ(r.find_node("test_uses_missing_symbol"), nullptr);
  EXPECT_TRUE(r.libraries().empty());
}

TEST(Plugins, LoadingTheSameFileTwiceIsHarmless) {
  PluginRegistry r;
  Diagnostics d;
  r.load_default_paths(d);
  r.load_directory(PluginRegistry::default_plugin_dir(), {}, d);
  EXPECT_FALSE(d.has_errors()) << d.str();
}

TEST(Plugins, LibraryOutlivesTheRegistryWhileANodeFromItLives) {
  std::unique_ptr<Node> node;
  std::shared_ptr<PluginLibrary> lib;
  {
    PluginRegistry r;
    Diagnostics d;
    r.load_default_paths(d);
    const NodeType* t = r.find_node("passthrough");
    ASSERT_NE(t, nullptr);
    node = t->make();
    lib = t->library;
  }
  // The registry is gone; the library must still be mapped for the node's destructor to run.
  EXPECT_EQ(lib.use_count(), 1);
  node.reset();
  lib.reset();
}

}  // namespace
}  // namespace pipekit::engine::test

namespace pipekit::engine::test {
namespace {

using ::testing::Contains;
using ::testing::HasSubstr;

GraphSpec spec_using(const std::string& types_yaml) {
  Diagnostics d;
  return load_graph_text("pipekit: 1\nnodes:\n" + types_yaml, "lazy.yaml", {}, d);
}

TEST(LazyPlugins, LoadsOnlyTheLibrariesAGraphNeedsOnceCached) {
  TempDir dir;
  const std::string cache = (dir.path / "cache" / "plugins.tsv").string();
  {
    PluginRegistry shipped;  // how many libraries the build ships
    Diagnostics sd;
    shipped.load_default_paths(sd);
    PluginRegistry first;  // nothing cached yet: everything is loaded, and remembered
    first.use_cache(cache);
    Diagnostics d;
    first.load_default_paths(d);
    first.load_directory(PIPEKIT_TEST_PLUGIN_DIR "/good", {}, d);
    EXPECT_EQ(first.libraries().size(), shipped.libraries().size() + 1);
  }
  ASSERT_TRUE(std::filesystem::exists(cache));
  PluginRegistry r;
  r.use_cache(cache);
  Diagnostics d;
  r.load_default_paths(d);
  r.load_directory(PIPEKIT_TEST_PLUGIN_DIR "/good", {}, d);
  EXPECT_TRUE(r.libraries().empty());
  EXPECT_THAT(r.node_type_names(), Contains("test_fail_at"));  // known for suggestions, not loaded
  r.load_for(spec_using("  s: {type: counter_source}\n  k: {type: null_sink, inputs: {in: s.out}}\n"), d);
  ASSERT_EQ(r.libraries().size(), 1u);
  EXPECT_THAT(r.libraries()[0]->path, HasSubstr("libpipekit_core.so"));
  EXPECT_EQ(r.find_node("test_fail_at"), nullptr);
  r.load_for(spec_using("  f: {type: test_fail_at}\n"), d);
  EXPECT_NE(r.find_node("test_fail_at"), nullptr);
  EXPECT_FALSE(d.has_errors()) << d.str();
}

TEST(LazyPlugins, ChangedLibraryIsLoadedAgainAndCorruptCacheIsIgnored) {
  TempDir dir;
  const std::string cache = (dir.path / "plugins.tsv").string();
  const auto lib = dir.path / "plugins" / "libpipekit_testing.so";
  std::filesystem::create_directories(lib.parent_path());
  std::filesystem::copy_file(PIPEKIT_TEST_PLUGIN_DIR "/good/libpipekit_testing.so", lib);
  {
    PluginRegistry first;
    first.use_cache(cache);
    Diagnostics d;
    first.load_directory(lib.parent_path().string(), {}, d);
  }
  std::filesystem::last_write_time(lib, std::filesystem::last_write_time(lib) + std::chrono::seconds(5));
  {
    PluginRegistry r;
    r.use_cache(cache);
    Diagnostics d;
    r.load_directory(lib.parent_path().string(), {}, d);
    EXPECT_EQ(r.libraries().size(), 1u);  // stale entry: loaded at once
  }
  std::ofstream(cache) << "garbage\tx\ny\n/\t1\t2\n";
  PluginRegistry r;
  r.use_cache(cache);
  Diagnostics d;
  r.load_directory(lib.parent_path().string(), {}, d);
  EXPECT_EQ(r.libraries().size(), 1u);
  EXPECT_FALSE(d.has_errors()) << d.str();
}

TEST(LazyPlugins, CacheLocationFollowsTheEnvironment) {
  setenv("PIPEKIT_CACHE_DIR", "/var/cache/pk", 1);
  EXPECT_EQ(PluginRegistry::default_cache_file(), "/var/cache/pk/plugins-abi" + std::to_string(PIPEKIT_ABI_VERSION) + ".tsv");
  setenv("PIPEKIT_CACHE_DIR", "off", 1);
  EXPECT_EQ(PluginRegistry::default_cache_file(), "");
  unsetenv("PIPEKIT_CACHE_DIR");
  setenv("XDG_CACHE_HOME", "/xdg", 1);
  EXPECT_EQ(PluginRegistry::default_cache_file(), "/xdg/pipekit/plugins-abi" + std::to_string(PIPEKIT_ABI_VERSION) + ".tsv");
}

}  // namespace
}  // namespace pipekit::engine::test

namespace pipekit::engine::test {
namespace {

TEST(LazyPlugins, CacheIsNotRewrittenWhenNothingChanged) {
  TempDir dir;
  const std::string cache = (dir.path / "plugins.tsv").string();
  for (int i = 0; i < 2; ++i) {
    PluginRegistry r;
    r.use_cache(cache);
    Diagnostics d;
    r.load_default_paths(d);
    r.load_all(d);
  }
  const auto written = std::filesystem::last_write_time(cache);
  std::filesystem::last_write_time(cache, written - std::chrono::hours(1));
  {
    PluginRegistry r;
    r.use_cache(cache);
    Diagnostics d;
    r.load_default_paths(d);
    r.load_all(d);  // opens the library the cache knows, unchanged
  }
  EXPECT_EQ(std::filesystem::last_write_time(cache), written - std::chrono::hours(1));
}

}  // namespace
}  // namespace pipekit::engine::test
