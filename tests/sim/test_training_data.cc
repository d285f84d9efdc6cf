// A tiny training-data run: rounds -> candidates -> grasp images + both labels -> HDF5, read back.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <filesystem>

#include "../test_support.h"
#include "vgrasp/core/error.h"
#include "vgrasp/sim/training_data.h"

using namespace vgrasp;
using namespace vgrasp::sim;
using namespace vgrasp::world_model;

namespace {
// Read back with the real library; a dataset that is missing or unreadable is a failure here,
// never a vector of zeros.
std::vector<hsize_t> dims_of(hid_t f, const char* name) {
  const hid_t ds = H5Dopen2(f, name, H5P_DEFAULT);
  if (ds < 0) {
    ADD_FAILURE() << "no dataset " << name;
    return {};
  }
  const hid_t sp = H5Dget_space(ds);
  std::vector<hsize_t> d(static_cast<size_t>(H5Sget_simple_extent_ndims(sp)));
  H5Sget_simple_extent_dims(sp, d.data(), nullptr);
  H5Sclose(sp);
  H5Dclose(ds);
  return d;
}
template <typename T>
std::vector<T> read(hid_t f, const char* name, hid_t type, size_t n) {
  std::vector<T> v(n);
  const hid_t ds = H5Dopen2(f, name, H5P_DEFAULT);
  if (ds < 0) {
    ADD_FAILURE() << "no dataset " << name;
    return {};
  }
  const hid_t sp = H5Dget_space(ds);
  const hssize_t count = H5Sget_simple_extent_npoints(sp);
  H5Sclose(sp);
  EXPECT_EQ(count, static_cast<hssize_t>(n)) << name << ": element count";
  if (count != static_cast<hssize_t>(n) ||
      H5Dread(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0) {
    ADD_FAILURE() << "cannot read " << name;
    v.clear();
  }
  H5Dclose(ds);
  return v;
}
}  // namespace

TEST(TrainingData, ATinyRunWritesImagesAndBothLabelsToHdf5) {
  TrainingDataParams p;
  p.scene_files = {std::string(VGRASP_SOURCE_DIR) + "/scenes/tabletop.yaml"};
  p.rounds = 2;  // one with one camera, one with two
  p.candidates_per_round = 6;
  p.candidates = 2400;  // 300 samples x 8 orientations
  p.progress = false;
  const auto path = (vgrasp::test::temp_dir() / "vgrasp_training_test.h5").string();
  const TrainingDataStats st = generate_training_data(p, path);
  EXPECT_EQ(st.rounds, 2);
  ASSERT_EQ(st.examples, 12);
  ASSERT_TRUE(std::filesystem::exists(path));
  for (const auto& e :  // no temporary of this file left behind (PATH.tmp.XXXXXX)
       std::filesystem::directory_iterator(std::filesystem::path(path).parent_path()))
    EXPECT_NE(e.path().filename().string().rfind("vgrasp_training_test.h5.tmp", 0), 0u) << e.path();
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  EXPECT_EQ(dims_of(f, "images"), (std::vector<hsize_t>{12, 15, 60, 60}));
  EXPECT_EQ(dims_of(f, "hand_pose"), (std::vector<hsize_t>{12, 4, 4}));
  const auto phys = read<int8_t>(f, "label_physics", H5T_NATIVE_INT8, 12);
  const auto geo = read<int8_t>(f, "label_geometric", H5T_NATIVE_INT8, 12);
  const auto seeds = read<uint64_t>(f, "scene_seed", H5T_NATIVE_UINT64, 12);
  const auto cams = read<int8_t>(f, "cameras", H5T_NATIVE_INT8, 12);
  ASSERT_EQ(phys.size(), 12u);
  ASSERT_EQ(geo.size(), 12u);
  ASSERT_EQ(seeds.size(), 12u);
  ASSERT_EQ(cams.size(), 12u);
  for (int i = 0; i < 12; ++i) {
    EXPECT_TRUE(phys[i] == 0 || phys[i] == 1);
    EXPECT_TRUE(geo[i] == 0 || geo[i] == 1);
    EXPECT_GE(seeds[i], 100000u);  // disjoint from development and evaluation seeds
  }
  EXPECT_EQ(cams[0], 1);
  EXPECT_EQ(cams[11], 2);
  // The file's labels are the ones the run counted.
  int phys_pos = 0, geo_pos = 0;
  for (int i = 0; i < 12; ++i) {
    phys_pos += phys[i];
    geo_pos += geo[i];
  }
  EXPECT_EQ(phys_pos, st.physics_positive);
  EXPECT_EQ(geo_pos, st.geometric_positive);
  const auto img = read<uint8_t>(f, "images", H5T_NATIVE_UINT8, 12 * 15 * 3600);
  size_t nonzero = 0;
  for (uint8_t v : img) nonzero += v > 0;
  EXPECT_GT(nonzero, 1000u);  // the images are not blank
  H5Fclose(f);
  // Same parameters, same file contents (deterministic per seed), also when two worker processes
  // share the rounds.
  const auto path2 = path + ".again.h5";
  TrainingDataParams two = p;
  two.jobs = 2;
  generate_training_data(two, path2);
  EXPECT_FALSE(std::filesystem::exists(path2 + ".part0"));
  EXPECT_FALSE(std::filesystem::exists(path2 + ".part1"));
  const hid_t f2 = H5Fopen(path2.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_EQ(read<int8_t>(f2, "label_physics", H5T_NATIVE_INT8, 12), phys);
  EXPECT_EQ(read<uint8_t>(f2, "images", H5T_NATIVE_UINT8, 12 * 15 * 3600), img);
  EXPECT_EQ(read<int8_t>(f2, "label_geometric", H5T_NATIVE_INT8, 12), geo);
  EXPECT_EQ(read<uint64_t>(f2, "scene_seed", H5T_NATIVE_UINT64, 12), seeds);
  H5Fclose(f2);
  TrainingDataParams bad = p;
  bad.first_seed = 1000;
  EXPECT_THROW(generate_training_data(bad, path), Error);
}
