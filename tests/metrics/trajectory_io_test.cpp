// Trajectory readers/writers: real files, round trips, evo's quaternion normalisation and
// strict "file:line: what" errors on malformed input.
#include "vantage/metrics/trajectory_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "test_util.h"

namespace vantage {
namespace {

using ::testing::HasSubstr;
using testing_util::DataPath;
using testing_util::TempPath;
using testing_util::WriteTempFile;

TEST(TrajectoryIo, ReadsTheRealFilesWithTheirPoseCounts) {
  struct Case {
    const char* file;
    TrajectoryFormat format;
    std::size_t poses;  // data lines (wc -l minus '#' lines)
  };
  const Case cases[] = {
      {"freiburg1_xyz-groundtruth.txt", TrajectoryFormat::kTum, 3000},
      {"freiburg1_xyz-rgbdslam.txt", TrajectoryFormat::kTum, 788},
      {"fr2_desk_groundtruth.txt", TrajectoryFormat::kTum, 20957},
      {"fr2_desk_ORB.txt", TrajectoryFormat::kTum, 2893},
      {"KITTI_00_gt.txt", TrajectoryFormat::kKitti, 4541},
      {"KITTI_00_ORB.txt", TrajectoryFormat::kKitti, 4541},
      {"V102_groundtruth.csv", TrajectoryFormat::kEuroc, 16702},
      {"V102.txt", TrajectoryFormat::kTum, 807},
  };
  for (const Case& c : cases) {
    StatusOr<StampedTrajectory> t = ReadTrajectory(DataPath(c.file), c.format);
    ASSERT_TRUE(t.ok()) << c.file << ": " << t.status().ToString();
    EXPECT_EQ(t->size(), c.poses) << c.file;
    EXPECT_EQ(t->IsStamped(), c.format != TrajectoryFormat::kKitti) << c.file;
    EXPECT_TRUE(t->Validate().ok()) << c.file;
  }
}

TEST(TrajectoryIo, TumFieldsLandWhereTheFormatSays) {
  // First data line of fr1/xyz rgbdslam: t tx ty tz qx qy qz qw.
  StatusOr<StampedTrajectory> t = ReadTumTrajectory(DataPath("freiburg1_xyz-rgbdslam.txt"));
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(t->timestamps[0], 1305031102.160407);
  EXPECT_EQ(t->position(0), Eigen::Vector3d(1.344379, 0.627206, 1.661754));
  Eigen::Quaterniond q(-0.326553, 0.658249, 0.611043, -0.294444);
  q.normalize();
  EXPECT_TRUE(t->poses[0].linear().isApprox(q.toRotationMatrix(), 1e-14));
}

TEST(TrajectoryIo, EurocStampsAreNanosecondsAndQuaternionIsWFirst) {
  // 1403715524907143168,0.515356,1.996773,0.971104,0.161996,0.789985,-0.205376,0.554528,...
  StatusOr<StampedTrajectory> t = ReadEurocCsv(DataPath("V102_groundtruth.csv"));
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(t->timestamps[0], 1403715524907143168.0 / 1e9);  // evo: float(ns) / 1e9
  EXPECT_EQ(t->position(0), Eigen::Vector3d(0.515356, 1.996773, 0.971104));
  Eigen::Quaterniond q(0.161996, 0.789985, -0.205376, 0.554528);
  q.normalize();
  EXPECT_TRUE(t->poses[0].linear().isApprox(q.toRotationMatrix(), 1e-14));
}

TEST(TrajectoryIo, KittiRowsAreTheThreeByFourMatrix) {
  const std::string path = WriteTempFile("k.txt", "1 2 3 4 5 6 7 8 9 10 11 12\n");
  StatusOr<StampedTrajectory> t = ReadKittiPoses(path);
  ASSERT_TRUE(t.ok()) << t.status().ToString();
  Eigen::Matrix4d expected;
  expected << 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 0, 0, 0, 1;
  EXPECT_EQ(t->poses[0].matrix(), expected);  // kept as read, not re-orthonormalised
  EXPECT_FALSE(t->IsStamped());
}

TEST(TrajectoryIo, QuaternionsAreNormalisedLikeEvo) {
  // The same rotation written with a scaled quaternion: q and 3q give the same pose.
  const std::string path =
      WriteTempFile("q.txt", "0 1 2 3 0.1 0.2 0.3 0.9\n1 1 2 3 0.3 0.6 0.9 2.7\n");
  StatusOr<StampedTrajectory> t = ReadTumTrajectory(path);
  ASSERT_TRUE(t.ok()) << t.status().ToString();
  EXPECT_TRUE(t->poses[0].linear().isApprox(t->poses[1].linear(), 1e-15));
  const Eigen::Matrix3d r = t->poses[0].linear();
  EXPECT_NEAR((r.transpose() * r - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-15);
  EXPECT_NEAR(r.determinant(), 1.0, 1e-15);
}

TEST(TrajectoryIo, CommentsBlankLinesTabsAndCrlfAreAccepted) {
  const std::string path = WriteTempFile(
      "c.txt", "# header\r\n\r\n  # indented comment\n0\t1 2 3 0 0 0 1\r\n\n1 4 5 6 0 0 0 1");
  StatusOr<StampedTrajectory> t = ReadTumTrajectory(path);
  ASSERT_TRUE(t.ok()) << t.status().ToString();
  ASSERT_EQ(t->size(), 2u);
  EXPECT_EQ(t->position(1), Eigen::Vector3d(4, 5, 6));
}

// Every malformed input is an error naming the file and the line.
TEST(TrajectoryIo, MalformedLinesNameFileAndLine) {
  struct Case {
    const char* name;
    TrajectoryFormat format;
    const char* content;
    const char* where;  // ":<line>: "
    const char* what;
  };
  const Case cases[] = {
      {"few.txt", TrajectoryFormat::kTum, "# h\n0 1 2 3 0 0 0 1\n1 1 2 3 0 0 1\n",
       ":3: ", "expected 8 values"},
      {"many.txt", TrajectoryFormat::kTum, "0 1 2 3 0 0 0 1 9\n", ":1: ", "got 9"},
      {"word.txt", TrajectoryFormat::kTum, "0 1 2 3 0 0 0 1\n1 1 x 3 0 0 0 1\n",
       ":2: ", "field 3 ('x') is not a number"},
      {"nan.txt", TrajectoryFormat::kTum, "0 1 2 nan 0 0 0 1\n", ":1: ", "not finite"},
      {"inf.txt", TrajectoryFormat::kTum, "\n\n0 1 2 3 0 0 0 inf\n", ":3: ", "not finite"},
      {"zeroq.txt", TrajectoryFormat::kTum, "0 1 2 3 0 0 0 0\n", ":1: ", "zero norm"},
      {"junk.txt", TrajectoryFormat::kTum, "0 1 2 3 0 0 0 1abc\n", ":1: ", "not a number"},
      {"kitti.txt", TrajectoryFormat::kKitti, "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 0 0 1 0 0\n",
       ":2: ", "expected 12 values"},
      {"euroc_short.csv", TrajectoryFormat::kEuroc, "#t\n1,2,3,4,1,0,0\n",
       ":2: ", "at least 8 values"},
      {"euroc_ragged.csv", TrajectoryFormat::kEuroc, "#t\n1,2,3,4,1,0,0,0,5\n2,2,3,4,1,0,0,0\n",
       ":3: ", "like the first data row"},
      {"euroc_empty_field.csv", TrajectoryFormat::kEuroc, "1,2,,4,1,0,0,0\n",
       ":1: ", "field 3 ('') is not a number"},
  };
  for (const Case& c : cases) {
    const std::string path = WriteTempFile(c.name, c.content);
    StatusOr<StampedTrajectory> t = ReadTrajectory(path, c.format);
    ASSERT_FALSE(t.ok()) << c.name;
    EXPECT_EQ(t.status().code(), StatusCode::kParseError) << c.name;
    EXPECT_THAT(t.status().message(), HasSubstr(path + c.where)) << t.status().message();
    EXPECT_THAT(t.status().message(), HasSubstr(c.what)) << t.status().message();
  }
}

TEST(TrajectoryIo, EmptyAndMissingFilesAreErrors) {
  const std::string empty = WriteTempFile("empty.txt", "# only a comment\n\n");
  StatusOr<StampedTrajectory> t = ReadTumTrajectory(empty);
  ASSERT_FALSE(t.ok());
  EXPECT_THAT(t.status().message(), HasSubstr(empty + ": no poses"));

  const std::string missing = TempPath("x") + ".does_not_exist";
  t = ReadKittiPoses(missing);
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(t.status().code(), StatusCode::kNotFound);
  EXPECT_THAT(t.status().message(), HasSubstr(missing));
}

// Quaternion -> matrix -> quaternion -> matrix: a few ulps of entries of magnitude <= 1.
constexpr double kRotationRoundTripTolerance = 4e-15;

StampedTrajectory RandomTrajectory(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  StampedTrajectory t;
  double stamp = 1.3e9 + u(rng);
  for (std::size_t i = 0; i < n; ++i) {
    stamp += 0.01 + 0.001 * std::abs(u(rng));
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() =
        Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
    pose.translation() = Eigen::Vector3d(u(rng), u(rng), u(rng));
    t.timestamps.push_back(stamp);
    t.poses.push_back(pose);
  }
  return t;
}

void ExpectSamePoses(const StampedTrajectory& a, const StampedTrajectory& b, double rotation_tol) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.position(i), b.position(i)) << i;  // shortest round-trip printing: exact
    EXPECT_LE((a.poses[i].linear() - b.poses[i].linear()).cwiseAbs().maxCoeff(), rotation_tol) << i;
  }
}

TEST(TrajectoryIo, TumWriterRoundTripsThroughReader) {
  const StampedTrajectory t = RandomTrajectory(200, 1);
  const std::string path = TempPath("rt.tum");
  ASSERT_TRUE(WriteTumTrajectory(path, t).ok());
  StatusOr<StampedTrajectory> back = ReadTumTrajectory(path);
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(back->timestamps, t.timestamps);
  ExpectSamePoses(t, *back, kRotationRoundTripTolerance);
}

TEST(TrajectoryIo, KittiWriterRoundTripsExactly) {
  // Also a real, not exactly orthonormal, KITTI file: the 12 numbers survive bit for bit.
  StatusOr<StampedTrajectory> t = ReadKittiPoses(DataPath("KITTI_00_ORB.txt"));
  ASSERT_TRUE(t.ok());
  const std::string path = TempPath("rt.kitti");
  ASSERT_TRUE(WriteKittiPoses(path, *t).ok());
  StatusOr<StampedTrajectory> back = ReadKittiPoses(path);
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  ASSERT_EQ(back->size(), t->size());
  for (std::size_t i = 0; i < t->size(); ++i) {
    EXPECT_EQ(back->poses[i].matrix(), t->poses[i].matrix()) << i;
  }
}

TEST(TrajectoryIo, EurocWriterRoundTripsThroughReader) {
  StatusOr<StampedTrajectory> t = ReadEurocCsv(DataPath("V102_groundtruth.csv"));
  ASSERT_TRUE(t.ok());
  const std::string path = TempPath("rt.csv");
  ASSERT_TRUE(WriteEurocCsv(path, *t).ok());
  StatusOr<StampedTrajectory> back = ReadEurocCsv(path);
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  ASSERT_EQ(back->size(), t->size());
  // Integer nanoseconds of a double of seconds: within the double's resolution at 1.4e9 s
  // (ulp 2.4e-7 s), not bit-exact.
  constexpr double kStampTolerance = 5e-7;
  for (std::size_t i = 0; i < t->size(); ++i) {
    EXPECT_NEAR(back->timestamps[i], t->timestamps[i], kStampTolerance) << i;
  }
  ExpectSamePoses(*t, *back, kRotationRoundTripTolerance);
}

TEST(TrajectoryIo, WritersRejectInvalidTrajectories) {
  StampedTrajectory unstamped;
  unstamped.poses.push_back(Eigen::Isometry3d::Identity());
  EXPECT_FALSE(WriteTumTrajectory(TempPath("a.tum"), unstamped).ok());
  EXPECT_FALSE(WriteEurocCsv(TempPath("a.csv"), unstamped).ok());
  EXPECT_TRUE(WriteKittiPoses(TempPath("a.kitti"), unstamped).ok());
  EXPECT_FALSE(WriteKittiPoses(TempPath("b.kitti"), StampedTrajectory{}).ok());
  const Status s = WriteKittiPoses("/nonexistent_dir_for_vantage/x.kitti", unstamped);
  EXPECT_EQ(s.code(), StatusCode::kIoError);
  EXPECT_THAT(s.message(), HasSubstr("/nonexistent_dir_for_vantage/x.kitti"));
}

TEST(TrajectoryIo, FormatNamesParse) {
  EXPECT_EQ(*ParseTrajectoryFormat("tum"), TrajectoryFormat::kTum);
  EXPECT_EQ(*ParseTrajectoryFormat("kitti"), TrajectoryFormat::kKitti);
  EXPECT_EQ(*ParseTrajectoryFormat("euroc"), TrajectoryFormat::kEuroc);
  EXPECT_FALSE(ParseTrajectoryFormat("bag").ok());
}

}  // namespace
}  // namespace vantage
