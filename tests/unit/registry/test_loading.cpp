// Loading and refusing plugins, records, object creation and its errors, in a
// closed world (with_search_path: no environment, no executable folder).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>

#include "registry_test_support.hpp"

namespace contactid {
namespace {

using test::kBadDir;
using test::kGoodDir;
using test::plugin_file;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::Not;

std::vector<std::string> names(const Registry& registry) {
  std::vector<std::string> out;
  for (const PluginRecord& record : registry.plugins()) out.push_back(record.name);
  return out;
}

std::string reason_for(const Registry& registry, const std::string& file_stem) {
  const RefusedPlugin* refused = test::find_refused(registry, plugin_file(kBadDir, file_stem));
  return refused ? refused->reason : "<not refused>";
}

template <class F>
std::string plugin_error_of(F&& f) {
  try {
    f();
  } catch (const PluginError& e) {
    return e.what();
  }
  return "<no PluginError>";
}

class RegistryLoading : public ::testing::Test {
 protected:
  Registry registry_ = Registry::with_search_path({kGoodDir, kBadDir});
};

TEST_F(RegistryLoading, GoodPluginsLoadInFileNameOrderDespiteTheBadOnes) {
  EXPECT_THAT(names(registry_),
              ElementsAre("test_factory_throws", "test_fixed_in_object", "test_point_on_plane"));
  EXPECT_THAT(registry_.search_path(), ElementsAre(kGoodDir, kBadDir));
  EXPECT_TRUE(registry_.missing_folders().empty());
}

TEST_F(RegistryLoading, EveryBadFileIsRefusedOnceAndUnprefixedFilesAreIgnored) {
  std::vector<std::string> refused;
  for (const RefusedPlugin& r : registry_.refused()) refused.push_back(r.path.filename().string());
  std::sort(refused.begin(), refused.end());
  EXPECT_THAT(refused,
              ElementsAre("contactid_plugin_bad_exact.so", "contactid_plugin_bad_kind.so",
                          "contactid_plugin_entry_throws.so", "contactid_plugin_garbage.so",
                          "contactid_plugin_no_alias.so", "contactid_plugin_no_factory.so",
                          "contactid_plugin_null_descriptor.so", "contactid_plugin_wide_exact.so",
                          "contactid_plugin_wrong_abi.so"));
}

TEST_F(RegistryLoading, NotALibraryKeepsTheLoaderMessage) {
  const std::string reason = reason_for(registry_, "garbage");
  EXPECT_THAT(reason, HasSubstr("not a loadable library"));
  // Boost.DLL's throwing overload appends dlerror(), which names the file.
  EXPECT_THAT(reason, HasSubstr("dlerror"));
  EXPECT_THAT(reason, HasSubstr("contactid_plugin_garbage.so"));
}

TEST_F(RegistryLoading, LibraryWithoutAliasIsRefused) {
  EXPECT_THAT(reason_for(registry_, "no_alias"), HasSubstr("no 'contactid_plugin_entry' alias"));
}

TEST_F(RegistryLoading, WrongAbiIsRefusedFieldByFieldBeforeTheDescriptorIsRead) {
  // The fixture's descriptor pointer is garbage: getting here at all shows
  // the tag was checked first.
  const std::string reason = reason_for(registry_, "wrong_abi");
  EXPECT_THAT(reason, HasSubstr("ABI version 999, this build expects " +
                                std::to_string(kPluginAbiVersion)));
  EXPECT_THAT(reason, Not(HasSubstr("Eigen version")));  // equal fields are not listed
}

TEST_F(RegistryLoading, InconsistentEntriesAreRefusedNamingTheProblem) {
  EXPECT_THAT(reason_for(registry_, "no_factory"),
              HasSubstr("'test_no_factory': a contact model without create_contact_model"));
  EXPECT_THAT(reason_for(registry_, "bad_kind"), HasSubstr("kind 7"));
  EXPECT_THAT(reason_for(registry_, "null_descriptor"), HasSubstr("descriptor is null"));
  EXPECT_THAT(reason_for(registry_, "bad_exact"),
              HasSubstr("'test_bad_exact': exact condition residual count is 7 (at most 3)"));
  EXPECT_THAT(reason_for(registry_, "wide_exact"),
              HasSubstr("'test_wide_exact': exact condition parameter count is 33 (at most 32)"));
}

TEST_F(RegistryLoading, EntryThatThrowsIsRefusedWithItsMessage) {
  EXPECT_THAT(reason_for(registry_, "entry_throws"),
              HasSubstr("entry function threw: fixture: entry refuses to start"));
}

TEST_F(RegistryLoading, RecordCopiesTheDescriptor) {
  const PluginRecord* r = registry_.find("test_point_on_plane");
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(r->kind, PluginKind::contact_model);
  EXPECT_EQ(r->description, "tip point on a plane (registry test fixture)");
  EXPECT_THAT(r->parameters, ElementsAre("surface_height", "peg_length"));
  ASSERT_EQ(r->coordinates.size(), 4u);
  EXPECT_EQ(r->coordinates[0].name, "u");
  EXPECT_EQ(r->coordinates[0].side, Side::object);
  EXPECT_EQ(r->coordinates[3].name, "y");
  EXPECT_EQ(r->coordinates[3].side, Side::environment);
  EXPECT_EQ(r->coordinates[3].kind, CoordinateKind::tangential);
  EXPECT_THAT(r->derived, ElementsAre("tip_offset"));
  EXPECT_EQ(r->point_label, "contact");
  EXPECT_EQ(r->path, plugin_file(kGoodDir, "test_point_on_plane"));
  EXPECT_TRUE(r->abi == current_abi_tag());

  const PluginRecord* m = registry_.find("test_fixed_in_object");
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->kind, PluginKind::motion_constraint);
  EXPECT_TRUE(m->point_label.empty());
  EXPECT_EQ(registry_.find("test_wrong_abi"), nullptr);
  EXPECT_EQ(registry_.find("nothing"), nullptr);
}

TEST_F(RegistryLoading, CreatedObjectsWork) {
  auto model = registry_.create_contact_model("test_point_on_plane");
  ASSERT_NE(model, nullptr);
  EXPECT_STREQ(model->descriptor().name, "test_point_on_plane");

  const double upright[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  const double flipped[9] = {1, 0, 0, 0, -1, 0, 0, 0, -1};  // tip faces down
  const double p[3] = {0.1, 0.2, 0.3};
  double c_g[3] = {}, b_g[6] = {}, c_w[3] = {}, b_w[6] = {}, g[12] = {};
  const ContactPointAffine out{c_g, b_g, c_w, b_w, g};
  EXPECT_FALSE(model->describe(PoseView{0.0, upright, p}, out));
  ASSERT_TRUE(model->describe(PoseView{0.0, flipped, p}, out));
  EXPECT_THAT(b_g, ElementsAre(0, 0, 0, 0, 0, 1));
  EXPECT_THAT(b_w, ElementsAre(0, 0, 1, 0, 0, 0));
  EXPECT_THAT(g, ElementsAre(1, 0, 0, 0, 1, 0, 1, 0, 0, 0, 1, 0));

  auto motion = registry_.create_motion_constraint("test_fixed_in_object");
  ASSERT_NE(motion, nullptr);
  const auto& d = model->descriptor();
  std::uint8_t constant[4] = {9, 9, 9, 9};
  motion->classify({d.coordinates, d.coordinate_count}, constant);
  EXPECT_THAT(constant, ElementsAre(1, 1, 0, 0));
}

TEST_F(RegistryLoading, UnknownNameListsKnownPluginsOfThatKindAndTheSearchPath) {
  const std::string searched = "(searched: " + kGoodDir.string() + ", " + kBadDir.string() + ")";
  EXPECT_THAT(plugin_error_of([&] { registry_.create_contact_model("slide"); }),
              HasSubstr("no contact model plugin 'slide'; known: test_factory_throws, "
                        "test_point_on_plane " +
                        searched));
  EXPECT_THAT(
      plugin_error_of([&] { registry_.create_motion_constraint("slide"); }),
      HasSubstr("no motion constraint plugin 'slide'; known: test_fixed_in_object " + searched));
}

TEST_F(RegistryLoading, UnknownNameMentionsARefusedFileOfThatName) {
  const std::string message =
      plugin_error_of([&] { registry_.create_motion_constraint("wrong_abi"); });
  EXPECT_THAT(message, HasSubstr("contactid_plugin_wrong_abi.so was refused: ABI mismatch"));
}

TEST_F(RegistryLoading, AskingForTheWrongKindSaysWhatThePluginIs) {
  EXPECT_THAT(plugin_error_of([&] { registry_.create_contact_model("test_fixed_in_object"); }),
              HasSubstr("'test_fixed_in_object' is a motion constraint"));
  EXPECT_THAT(plugin_error_of([&] { registry_.create_motion_constraint("test_point_on_plane"); }),
              HasSubstr("'test_point_on_plane' is a contact model"));
}

TEST_F(RegistryLoading, FactoryExceptionBecomesPluginErrorNamingPluginAndFile) {
  const std::string message =
      plugin_error_of([&] { registry_.create_contact_model("test_factory_throws"); });
  EXPECT_THAT(message, HasSubstr("plugin 'test_factory_throws' (" +
                                 plugin_file(kGoodDir, "test_factory_throws").string() + ")"));
  EXPECT_THAT(message, HasSubstr("fixture: calibration table missing"));
}

TEST(RegistryFolders, MissingFolderIsNotedAndTheOthersStillLoad) {
  const auto nowhere = kGoodDir.parent_path() / "does_not_exist";
  const Registry registry = Registry::with_search_path({nowhere, kGoodDir});
  EXPECT_THAT(registry.missing_folders(), ElementsAre(nowhere));
  EXPECT_NE(registry.find("test_point_on_plane"), nullptr);
}

TEST(RegistryFolders, ListingShowsPathPluginsAndRefusals) {
  const auto nowhere = kGoodDir.parent_path() / "does_not_exist";
  const Registry registry = Registry::with_search_path({nowhere, kGoodDir, kBadDir});
  const std::string text = format_plugin_list(registry);
  EXPECT_THAT(text, HasSubstr("search path:\n  " + nowhere.string() + "  (missing)\n  " +
                              kGoodDir.string() + "\n"));
  EXPECT_THAT(text, HasSubstr("  test_point_on_plane  [contact model]  " +
                              plugin_file(kGoodDir, "test_point_on_plane").string() + "\n"));
  EXPECT_THAT(text, HasSubstr("parameters: surface_height, peg_length\n"));
  EXPECT_THAT(text, HasSubstr("tip point on a plane (registry test fixture)\n"));
  EXPECT_THAT(text, HasSubstr("test_fixed_in_object  [motion constraint]"));
  const auto refused_at = text.find("refused:\n");
  ASSERT_NE(refused_at, std::string::npos);
  EXPECT_THAT(text.substr(refused_at), HasSubstr(plugin_file(kBadDir, "no_alias").string() +
                                                 ": no 'contactid_plugin_entry'"));
}

TEST(RegistryFolders, EmptyListingSaysNone) {
  const Registry registry = Registry::with_search_path({});
  EXPECT_EQ(format_plugin_list(registry), "search path:\nplugins: (none)\nrefused: (none)\n");
  EXPECT_THAT(plugin_error_of([&] { registry.create_contact_model("c1"); }),
              HasSubstr("known: (none) (searched: (none))"));
}

}  // namespace
}  // namespace contactid
