// The bag readers on files the formats' reference writers made (tests/fixtures/bags:
// make_mcap.mjs, @mcap/core with @foxglove/rosmsg2-serialization; make_ros1.py, Debian's
// python3-rosbag), held against the same run as a CSV; and each damaged file refused as
// its message says.
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "core/bag_poses.hpp"
#include "core/db3_read.hpp"
#include "core/error.hpp"
#include "core/file_bytes.hpp"
#include "core/log_read.hpp"
#include "core/mcap_read.hpp"
#include "core/ros1_bag.hpp"
#include "core/ros2_message.hpp"

namespace magnav {
namespace {

std::string fixture(const std::string& name) { return std::string(MAGNAV_SOURCE_DIR) + "/tests/fixtures/bags/" + name; }

std::string bytes_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string refusal(const std::string& bytes, const std::string& topic = "") {
  try {
    read_mcap_poses(bytes, "bag.mcap", topic);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(read)";
}

TEST(McapBags, TheReferenceWritersBagReadsAsItsCsvTwin) {
  const TelemetryTable bag = read_log(fixture("odom-run.mcap"));
  // Its chunks decompressed on a second core while the first reads: the same rows.
  TelemetryReadOptions one, two;
  one.parallelism.threads = 1, two.parallelism.threads = 2;
  const TelemetryTable by_one = read_log(fixture("odom-run.mcap"), one),
                       by_two = read_log(fixture("odom-run.mcap"), two);
  EXPECT_EQ(by_one.columns, by_two.columns);
  EXPECT_EQ(by_one.columns, bag.columns);
  const TelemetryTable csv = read_log(fixture("odom-run.csv"));
  ASSERT_EQ(bag.rows(), csv.rows());
  ASSERT_GT(bag.rows(), 200u);
  for (TelemetryColumn c :
       {TelemetryColumn::t_s, TelemetryColumn::x_mm, TelemetryColumn::y_mm, TelemetryColumn::heading_rad}) {
    const Column<double>& a = *bag.column(c);
    const Column<double>& b = *csv.column(c);
    for (std::size_t i = 0; i < a.size(); ++i) {
      ASSERT_NEAR(a[i], b[i], 1e-9 * std::max(1.0, std::abs(b[i]))) << telemetry_column_name(c) << " row " << i;
    }
  }
}

// A rosbag2 SQLite bag of Humble: no schemas in it, so Odometry is decoded from the known
// definition; the same CDR bytes as the MCAP's, the same rows as the CSV's.
TEST(Db3Bags, AHumbleDb3ReadsAsItsCsvTwinAndItsOtherTopicIsSaidUnread) {
  const TelemetryTable bag = read_log(fixture("odom-run.db3"));
  const TelemetryTable csv = read_log(fixture("odom-run.csv"));
  ASSERT_EQ(bag.rows(), csv.rows());
  for (TelemetryColumn c :
       {TelemetryColumn::t_s, TelemetryColumn::x_mm, TelemetryColumn::y_mm, TelemetryColumn::heading_rad}) {
    for (std::size_t i = 0; i < bag.rows(); ++i) {
      ASSERT_NEAR((*bag.column(c))[i], (*csv.column(c))[i], 1e-9 * std::max(1.0, std::abs((*csv.column(c))[i])));
    }
  }
  // The same file's bytes in memory (as the fuzz target reads them) give the same rows.
  const std::string bytes = bytes_of(fixture("odom-run.db3"));
  const TelemetryTable in_memory = read_bag_poses(Db3Bag(bytes, "odom-run.db3"), "odom-run.db3", "");
  EXPECT_EQ(*in_memory.column(TelemetryColumn::x_mm), *bag.column(TelemetryColumn::x_mm));
  const nlohmann::json info = log_info_json(fixture("odom-run.db3"));
  EXPECT_EQ(info["format"], "rosbag2 SQLite (db3) bag");
  ASSERT_EQ(info["topics"].size(), 2u);
  EXPECT_EQ(info["topics"][0]["messages"], 253);
  EXPECT_EQ(info["topics"][1]["why_not"], "no schema in the bag, and not a pose type known without one");
  try {
    TelemetryReadOptions o;
    o.topic = "/chatter";
    read_log(fixture("odom-run.db3"), o);
    ADD_FAILURE() << "a topic of an unknown type was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("topic /chatter (std_msgs/msg/String) is not read (no schema in the bag"),
              std::string::npos)
        << e.what();
  }
}

// Every pose column of `bag` within 1e-9 (relative) of the CSV twin's.
void expect_rows_of_csv(const TelemetryTable& bag, const TelemetryTable& csv, const std::string& what) {
  ASSERT_LE(bag.rows(), csv.rows()) << what;
  ASSERT_GT(bag.rows(), 0u) << what;
  for (TelemetryColumn c :
       {TelemetryColumn::t_s, TelemetryColumn::x_mm, TelemetryColumn::y_mm, TelemetryColumn::heading_rad}) {
    for (std::size_t i = 0; i < bag.rows(); ++i) {
      ASSERT_NEAR((*bag.column(c))[i], (*csv.column(c))[i], 1e-9 * std::max(1.0, std::abs((*csv.column(c))[i])))
          << what << ": " << telemetry_column_name(c) << " row " << i;
    }
  }
}

// A rosbag2 SQLite bag of Jazzy (make_jazzy_db3.mjs): its pose topic is a robot's own type,
// which only its message_definitions table defines. Read through that definition, its rows
// are the run's; the same bag without the table has no way to decode it, and says so.
TEST(Db3Bags, AJazzyDb3IsDecodedFromItsOwnMessageDefinitions) {
  const TelemetryTable jazzy = read_log(fixture("odom-jazzy.db3"));
  const TelemetryTable csv = read_log(fixture("odom-run.csv"));
  ASSERT_EQ(jazzy.rows(), csv.rows());
  expect_rows_of_csv(jazzy, csv, "odom-jazzy.db3");
  const std::string copy =
      (std::filesystem::temp_directory_path() / ("magnav-humble-" + std::to_string(::getpid()) + ".db3")).string();
  std::filesystem::copy_file(fixture("odom-jazzy.db3"), copy, std::filesystem::copy_options::overwrite_existing);
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(copy.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "DROP TABLE message_definitions", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(db);
  try {
    read_log(copy);
    ADD_FAILURE() << "a type with no definition was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("robot_msgs/msg/TrackedPose"), std::string::npos) << e.what();
  }
  std::filesystem::remove(copy);
}

std::string ros1_refusal(const std::string& bytes, const std::string& topic = "") {
  try {
    read_bag_poses(*open_ros1_bag(bytes, "run.bag"), "run.bag", topic);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(read)";
}

// python3-rosbag's bags (bz2, lz4 and uncompressed chunks): the ROS 1 Odometry decoded from
// the definition each connection carries (std_msgs/Header with its seq, `time` stamps),
// the rows the CSV's; the topics counted and timed from the index, none decompressed.
TEST(Ros1Bags, ReferenceWrittenBagsReadAsTheirCsvTwinInEveryCompression) {
  const TelemetryTable csv = read_log(fixture("odom-run.csv"));
  const TelemetryTable bz2 = read_log(fixture("odom-run.bag"));
  ASSERT_EQ(bz2.rows(), csv.rows());
  expect_rows_of_csv(bz2, csv, "bz2");
  ASSERT_NE(bytes_of(fixture("odom-lz4.bag")).find("compression=lz4"), std::string::npos);
  ASSERT_NE(bytes_of(fixture("odom-run.bag")).find("compression=bz2"), std::string::npos);
  for (const char* name : {"odom-lz4.bag", "odom-plain.bag"}) {
    const TelemetryTable t = read_log(fixture(name));
    EXPECT_EQ(t.rows(), 12u) << name;
    expect_rows_of_csv(t, csv, name);
  }
  const nlohmann::json info = log_info_json(fixture("odom-run.bag"));
  EXPECT_EQ(info["format"], "ROS 1 bag");
  ASSERT_EQ(info["topics"].size(), 3u);
  std::map<std::string, nlohmann::json> by_topic;
  for (const nlohmann::json& t : info["topics"]) by_topic[t["topic"]] = t;
  EXPECT_EQ(by_topic["/odom"]["messages"], 253);
  EXPECT_EQ(by_topic["/odom"]["type"], "nav_msgs/Odometry");
  EXPECT_TRUE(by_topic["/odom"]["read_by_analyze"].get<bool>());
  EXPECT_EQ(by_topic["/chatter"]["messages"], 13);
  EXPECT_FALSE(by_topic["/chatter"]["read_by_analyze"].get<bool>());
  // /chatter was written 2 ms after every 20th pose: its span is its own messages', not
  // its chunks'.
  const Column<double>& t_s = *csv.column(TelemetryColumn::t_s);
  EXPECT_NEAR(by_topic["/chatter"]["t_start_s"].get<double>(), t_s[0] + 0.002, 1e-6);
  EXPECT_NEAR(by_topic["/chatter"]["t_end_s"].get<double>(), t_s[240] + 0.002, 1e-6);
  EXPECT_NEAR(by_topic["/odom"]["t_end_s"].get<double>(), t_s.back(), 1e-6);
}

TelemetryTable read_frame(const std::string& path, const std::string& frame) {
  TelemetryReadOptions o;
  o.frame = frame;
  return read_log(path, o);
}

std::string frame_refusal(const std::string& path, const std::string& frame, const std::string& topic = "") {
  try {
    TelemetryReadOptions o;
    o.frame = frame;
    o.topic = topic;
    read_log(path, o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(read)";
}

// The pose of base_link in map through the transform tree (map -> odom at 1 Hz, odom ->
// base_link at 20 Hz, a static base_link -> laser), composed here as make_tf.mjs composed
// tf-run.csv with its own arithmetic; the same from the MCAP and the ROS 1 bag. Through
// odom alone it is odom-run.csv's path.
TEST(TfFrames, APathThroughTheTreeIsComposedAsItsWriterComposedIt) {
  const TelemetryTable expected = read_log(fixture("tf-run.csv"));
  for (const char* bag : {"tf-run.mcap", "tf-run.bag"}) {
    const TelemetryTable got = read_frame(fixture(bag), "map:base_link");
    ASSERT_EQ(got.rows(), expected.rows()) << bag;
    expect_rows_of_csv(got, expected, bag);
  }
  const TelemetryTable odom = read_frame(fixture("tf-run.mcap"), "odom:base_link");
  const TelemetryTable run = read_log(fixture("odom-run.csv"));
  ASSERT_EQ(odom.rows(), run.rows());
  for (std::size_t i = 0; i < run.rows(); ++i) {
    ASSERT_NEAR((*odom.column(TelemetryColumn::x_mm))[i], (*run.column(TelemetryColumn::x_mm))[i], 1e-9);
    ASSERT_NEAR((*odom.column(TelemetryColumn::t_s))[i], (*run.column(TelemetryColumn::t_s))[i] + 0.001, 1e-6);
  }
  // The static link composes: laser in map is base_link's pose 0.1 m ahead along its heading.
  const TelemetryTable laser = read_frame(fixture("tf-run.mcap"), "map:laser");
  ASSERT_EQ(laser.rows(), expected.rows());
  for (std::size_t i = 0; i < laser.rows(); i += 37) {
    const double h = (*expected.column(TelemetryColumn::heading_rad))[i];
    EXPECT_NEAR((*laser.column(TelemetryColumn::x_mm))[i],
                (*expected.column(TelemetryColumn::x_mm))[i] + 100 * std::cos(h), 1e-6);
    EXPECT_NEAR((*laser.column(TelemetryColumn::y_mm))[i],
                (*expected.column(TelemetryColumn::y_mm))[i] + 100 * std::sin(h), 1e-6);
  }
  EXPECT_NE(frame_refusal(fixture("tf-run.mcap"), "map").find("expected PARENT:CHILD, e.g. map:base_link"),
            std::string::npos);
  const std::string lost = frame_refusal(fixture("tf-run.bag"), "map:camera");
  EXPECT_NE(lost.find("never joins map to camera"), std::string::npos) << lost;
  EXPECT_NE(lost.find("map -> odom"), std::string::npos) << lost;
  EXPECT_NE(frame_refusal(fixture("odom-run.mcap"), "map:base_link").find("no tf2_msgs/TFMessage topic"),
            std::string::npos);
  EXPECT_NE(frame_refusal(fixture("tf-run.mcap"), "map:base_link", "/tf").find("not both"), std::string::npos);
  EXPECT_NE(frame_refusal(fixture("odom-run.csv"), "map:base_link").find("this is a telemetry CSV"), std::string::npos);
  EXPECT_NE(log_info_json(fixture("tf-run.mcap"))["topics"][0]["why_not"].get<std::string>().find("`frame`"),
            std::string::npos);
}

// An IMU beside the pose topic (make_imu.mjs: /imu at 100 Hz, pitching 2 degrees at
// 0.5 Hz on top of the heading): its pitch, interpolated at each pose's stamp, is the log's
// pitch_deg, as the generator interpolated it with its own arithmetic (imu-run.csv); none
// before the IMU's first sample.
TEST(ImuPitch, AnImuTopicsPitchIsReadAtEachPose) {
  TelemetryReadOptions o;
  o.pitch_topic = "/imu";
  const TelemetryTable got = read_log(fixture("imu-run.mcap"), o);
  const TelemetryTable expected = read_log(fixture("imu-run.csv"));
  ASSERT_EQ(got.rows(), expected.rows());
  expect_rows_of_csv(got, expected, "imu-run");
  const Column<double>& pitch = *got.column(TelemetryColumn::pitch_deg);
  const Column<double>& want = *expected.column(TelemetryColumn::pitch_deg);
  EXPECT_TRUE(std::isnan(pitch[0])) << "before the IMU's first sample";
  double largest = 0.0;
  for (std::size_t i = 1; i < pitch.size(); ++i) {
    // To 1e-6 degree: a stamp of 1.7e9 s holds its time to 2.4e-7 s, the pitch moves 6e-3 degrees a ms.
    ASSERT_NEAR(pitch[i], want[i], 1e-6) << "row " << i;
    largest = std::max(largest, std::abs(pitch[i]));
  }
  EXPECT_GT(largest, 1.9);
  EXPECT_LE(largest, 2.0);
  const auto refusal = [&](const std::string& topic) {
    try {
      TelemetryReadOptions bad;
      bad.pitch_topic = topic;
      read_log(fixture("imu-run.mcap"), bad);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(read)");
  };
  EXPECT_NE(refusal("/imu0").find("no topic /imu0; the bag has /odom"), std::string::npos) << refusal("/imu0");
  EXPECT_NE(refusal("/odom").find("has no stamped orientation"), std::string::npos) << refusal("/odom");
}

TEST(Ros1Bags, ADamagedOrWrongBagIsRefusedSayingWhy) {
  const std::string good = bytes_of(fixture("odom-run.bag"));
  EXPECT_EQ(ros1_refusal(good), "(read)");
  std::string old = good;
  old.replace(0, 13, "#ROSBAG V1.2\n");
  EXPECT_NE(ros1_refusal(old).find("older format than 2.0"), std::string::npos) << ros1_refusal(old);
  // Cut before its index (a recording stopped hard): refused with what mends it.
  EXPECT_NE(ros1_refusal(good.substr(0, good.size() / 2)).find("without its index"), std::string::npos);
  EXPECT_NE(ros1_refusal(good.substr(0, good.size() / 2)).find("rosbag reindex run.bag"), std::string::npos);
  // Its index cut short: a record past the end, with the byte where.
  EXPECT_NE(ros1_refusal(good.substr(0, good.size() - 10)).find("past the end (a damaged ROS 1 bag)"),
            std::string::npos)
      << ros1_refusal(good.substr(0, good.size() - 10));
  std::string squashed = good;
  squashed.replace(squashed.find("compression=bz2") + 12, 3, "xz2");
  EXPECT_NE(ros1_refusal(squashed).find("compression 'xz2' (none, bz2 and lz4 are read)"), std::string::npos)
      << ros1_refusal(squashed);
  // A chunk's bz2 stream damaged.
  std::string broken = good;
  broken[broken.find("BZh") + 40] ^= 0x55;
  EXPECT_NE(ros1_refusal(broken).find("does not decompress"), std::string::npos) << ros1_refusal(broken);
  EXPECT_NE(ros1_refusal(good, "/scan").find("no topic /scan; the bag has /odom (nav_msgs/Odometry)"),
            std::string::npos);
  EXPECT_NE(ros1_refusal(good, "/cmd_vel").find("carries no pose"), std::string::npos);
}

TEST(McapBags, TopicsAreCountedAndOnlyThePoseTopicIsRead) {
  const std::string bytes = bytes_of(fixture("odom-run.mcap"));
  const nlohmann::json topics = mcap_topics_json(bytes, "bag.mcap");
  ASSERT_EQ(topics.size(), 3u);
  std::map<std::string, std::pair<uint64_t, bool>> by_topic;
  for (const nlohmann::json& t : topics) by_topic[t["topic"]] = {t["messages"], t["read_by_analyze"]};
  EXPECT_EQ(by_topic["/odom"], std::make_pair(uint64_t{253}, true));
  EXPECT_EQ(by_topic["/cmd_vel"], std::make_pair(uint64_t{253}, false));
  EXPECT_EQ(by_topic["/chatter"], std::make_pair(uint64_t{13}, false));
  // The same poses through the summary's chunk index and through a linear scan.
  const TelemetryTable plain = read_log(fixture("odom-plain.mcap"));
  const TelemetryTable run = read_log(fixture("odom-run.mcap"));
  ASSERT_EQ(plain.rows(), 12u);
  // ... and through lz4 chunks (LZ4 frames).
  ASSERT_NE(bytes_of(fixture("odom-lz4.mcap")).find("lz4"), std::string::npos);
  const TelemetryTable lz4 = read_log(fixture("odom-lz4.mcap"));
  ASSERT_EQ(lz4.rows(), 12u);
  for (std::size_t i = 0; i < lz4.rows(); ++i) {
    EXPECT_EQ((*lz4.column(TelemetryColumn::y_mm))[i], (*run.column(TelemetryColumn::y_mm))[i]) << i;
  }
  for (std::size_t i = 0; i < plain.rows(); ++i)
    EXPECT_EQ((*plain.column(TelemetryColumn::x_mm))[i], (*run.column(TelemetryColumn::x_mm))[i]);
}

// rosbag2's default MCAP: uncompressed chunks that mix the topics, with the indexes. The
// poses are taken in place through each chunk's message index: the rows are the run's,
// a /chatter message damaged in such a chunk is never read (so its CRC, which covers it,
// is not checked), and an index that points at no message is refused.
TEST(McapBags, AnUncompressedMixedChunkIsReadThroughItsMessageIndex) {
  const std::string indexed = bytes_of(fixture("odom-indexed-plain.mcap"));
  const TelemetryTable run = read_log(fixture("odom-run.mcap"));
  const TelemetryTable in_place = read_mcap_poses(indexed, "bag.mcap", "");
  ASSERT_EQ(in_place.rows(), 60u);
  for (TelemetryColumn c : {TelemetryColumn::t_s, TelemetryColumn::x_mm, TelemetryColumn::heading_rad}) {
    for (std::size_t i = 0; i < in_place.rows(); ++i)
      ASSERT_EQ((*in_place.column(c))[i], (*run.column(c))[i]) << telemetry_column_name(c) << " row " << i;
  }
  std::string chatter = indexed;
  const std::size_t lap = chatter.find("lap timer 20");
  ASSERT_NE(lap, std::string::npos);
  chatter[lap] = 'L';
  EXPECT_EQ(read_mcap_poses(chatter, "bag.mcap", "").columns, in_place.columns);
  // The same file read by a scan (its summary offset cleared in the footer) checks every
  // chunk's CRC, and refuses it.
  std::string scanned = chatter;
  std::fill_n(scanned.end() - 8 - 4 - 8 - 8, 8, '\0');
  EXPECT_NE(refusal(scanned).find("CRC does not match"), std::string::npos) << refusal(scanned);
  // An /odom message's record turned into another opcode: its index now points at no
  // message. Its frame id "odom" lies 47 bytes into the record: opcode and length (9), the
  // message's channel, sequence and two times (22), the CDR header, stamp and the string's
  // length (16).
  std::string pointless = indexed;
  const std::size_t record = pointless.find(std::string("odom\0", 5)) - 47;
  ASSERT_EQ(pointless[record], '\x05');
  pointless[record] = '\x0C';
  EXPECT_NE(refusal(pointless).find("a message index that points at no message"), std::string::npos)
      << refusal(pointless);
}

// A part of a mapped file let go is read again as it was (the page cache keeps it).
TEST(FileBytes, APartLetGoReadsTheSameBytesAgain) {
  const std::string path = fixture("odom-indexed-plain.mcap");
  const std::string expected = bytes_of(path);
  const FileBytes bytes(path);
  ASSERT_EQ(bytes.view(), expected);
  bytes.release(bytes.view().substr(100, 40000));
  bytes.release(bytes.view());
  EXPECT_EQ(bytes.view(), expected);
}

TEST(McapBags, ADamagedOrWrongBagIsRefusedSayingWhy) {
  const std::string good = bytes_of(fixture("odom-run.mcap"));
  EXPECT_NE(refusal(good.substr(0, good.size() - 100)).find("truncated"), std::string::npos);
  std::string magic = good;
  magic[1] = 'X';
  EXPECT_NE(refusal(magic).find("not an MCAP file"), std::string::npos);
  EXPECT_NE(refusal(good, "/nope").find("no topic /nope; the bag has /odom (nav_msgs/msg/Odometry), /cmd_vel"),
            std::string::npos);
  EXPECT_NE(refusal(good, "/cmd_vel").find("carries no pose; the pose types read: nav_msgs/msg/Odometry"),
            std::string::npos);
  // An unknown compression: the chunk's own name of it (the first "zstd" after the header).
  std::string squashed = good;
  squashed.replace(squashed.find("zstd"), 4, "zstx");
  EXPECT_NE(refusal(squashed).find("a chunk compressed as 'zstx'"), std::string::npos) << refusal(squashed);
  // A byte of a message flipped inside an uncompressed chunk: its CRC no longer holds.
  std::string plain = bytes_of(fixture("odom-plain.mcap"));
  plain[plain.find("base_link") + 2] ^= 0x20;
  EXPECT_NE(refusal(plain).find("CRC does not match"), std::string::npos) << refusal(plain);
  // A summary changed: its CRC no longer holds.
  std::string summary = good;
  summary[summary.size() - 60] ^= 0x01;
  EXPECT_NE(refusal(summary).find("CRC"), std::string::npos) << refusal(summary);
  EXPECT_NE(refusal(bytes_of(fixture("odom-empty.mcap"))).find("topic /odom has no messages"), std::string::npos);
}

TEST(Ros2Messages, ASchemaIsParsedIntoItsTypesAndABadOneIsRefused) {
  const ros2::MessageDefs d = ros2::parse_ros2msg(
      "geometry_msgs/msg/PoseStamped",
      "std_msgs/Header header\nPose pose\n"
      "================================================================================\n"
      "MSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id\n"
      "================================================================================\n"
      "MSG: geometry_msgs/Pose\nPoint position\nQuaternion orientation\n"
      "================================================================================\n"
      "MSG: geometry_msgs/Point\nfloat64 x\nfloat64 y\nfloat64 z\nuint8 ORIGIN=0  # a constant, no field\n"
      "================================================================================\n"
      "MSG: geometry_msgs/Quaternion\nfloat64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n");
  EXPECT_EQ(ros2::type_at(d, "pose"), "geometry_msgs/Pose");
  EXPECT_EQ(ros2::type_at(d, "header.stamp"), "builtin_interfaces/Time");
  EXPECT_EQ(d.types.at("geometry_msgs/Point").size(), 3u);
  EXPECT_THROW(ros2::parse_ros2msg("a/msg/B", "Missing thing"), std::invalid_argument);
  EXPECT_THROW(ros2::parse_ros2msg("a/msg/B", "float64"), std::invalid_argument);
  // A CDR message written by hand, big-endian: header (sec, nanosec, "map"), then the pose.
  const ros2::CdrFields f(d, {"header.stamp.sec", "pose.position.y", "pose.orientation.w"});
  std::vector<uint8_t> m = {0, 0, 0, 0, 0, 0, 0, 7, 0, 0, 0, 9, 0, 0, 0, 4, 'm', 'a', 'p', 0};
  const auto put = [&](double v) {
    uint64_t u;
    std::memcpy(&u, &v, 8);
    for (int i = 7; i >= 0; --i) m.push_back(static_cast<uint8_t>(u >> (8 * i)));
  };
  for (double v : {1.0, -2.5, 0.0, 0.0, 0.0, 0.0, 0.5}) put(v);
  double out[3] = {};
  ASSERT_TRUE(f.decode(m, out));
  EXPECT_EQ(out[0], 7.0);
  EXPECT_EQ(out[1], -2.5);
  EXPECT_EQ(out[2], 0.5);
  m.resize(m.size() - 1);
  EXPECT_FALSE(f.decode(m, out)) << "a message shorter than its type";
}

// The CRC of random bytes of random lengths (some past a megabyte), whole and chained in
// two parts, equals a bit-by-bit CRC-32/ISO-HDLC written here from its definition.
TEST(McapBags, TheCrcIsTheSpecsCrc32) {
  EXPECT_EQ(mcap::crc32("123456789"), 0xCBF43926u);  // the check value of CRC-32/ISO-HDLC
  EXPECT_EQ(mcap::crc32(""), 0u);
  const auto bitwise = [](std::string_view s) {
    uint32_t c = 0xFFFFFFFFu;
    for (const char ch : s) {
      c ^= static_cast<uint8_t>(ch);
      for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
    }
    return ~c;
  };
  std::mt19937 rng(5);
  for (int trial = 0; trial < 12; ++trial) {
    std::string s(trial < 2 ? (1u << 20) + 13 + trial : rng() % 5000, '\0');
    for (char& ch : s) ch = static_cast<char>(rng());
    const std::size_t cut = s.empty() ? 0 : rng() % s.size();
    EXPECT_EQ(mcap::crc32(s), bitwise(s)) << s.size();
    EXPECT_EQ(mcap::crc32(std::string_view(s).substr(cut), mcap::crc32(std::string_view(s).substr(0, cut))),
              bitwise(s));
  }
}

}  // namespace
}  // namespace magnav
