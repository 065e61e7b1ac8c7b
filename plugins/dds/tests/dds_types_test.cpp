// The ROS 2 type names and layouts plugins/dds registers, and its header stamp, checked against
// ROS 2's conventions (rosidl_generator_dds_idl: <pkg>::msg::dds_::<Type>_, topics under rt/).
// A round trip through Cyclone's own CDR serializer (dds_write/dds_take in one participant)
// shows the generated layout carries every field.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "plugins/dds/dds_common.hpp"

namespace {

using namespace hf::dds;

TEST(DdsTypes, TypeNamesAreRos2s) {
  EXPECT_STREQ(descriptor(Kind::image)->m_typename, "sensor_msgs::msg::dds_::Image_");
  EXPECT_STREQ(descriptor(Kind::compressed)->m_typename,
               "sensor_msgs::msg::dds_::CompressedImage_");
  EXPECT_STREQ(descriptor(Kind::pose)->m_typename, "geometry_msgs::msg::dds_::PoseStamped_");
  EXPECT_STREQ(descriptor(Kind::point)->m_typename, "geometry_msgs::msg::dds_::PointStamped_");
  EXPECT_STREQ(descriptor(Kind::json)->m_typename, "handflow_msgs::msg::dds_::Packet_");
  EXPECT_EQ(wire_topic("ng2014/camera/left"), "rt/ng2014/camera/left");
  EXPECT_EQ(wire_topic("/hand/pose"), "rt/hand/pose");
}

TEST(DdsTypes, TopicNamesFollowRos2Rules) {
  EXPECT_EQ(topic_issue("hand/left_image"), "");
  EXPECT_NE(topic_issue(""), "");
  EXPECT_NE(topic_issue("hand/"), "");
  EXPECT_NE(topic_issue("hand//x"), "");
  EXPECT_NE(topic_issue("hand-x"), "");
  EXPECT_NE(topic_issue("1hand"), "");
}

TEST(DdsTypes, HeaderCarriesFrameMediaTimeAndCaptureTime) {
  hf::Timestamp ts{1234, steady_now_ns() - 5'000'000, 41.1333333};
  std_msgs_msg_dds__Header_ h{};
  const int64_t before = wall_now_ns();
  fill_header(h, ts, "camera_left");
  const Stamp s = read_header(h);
  free_header(h);
  EXPECT_EQ(s.frame, 1234);
  EXPECT_EQ(s.media_s, 41.1333333);  // exactly the double
  EXPECT_EQ(s.frame_id, "camera_left");
  // The capture was 5 ms before the call: the wall-clock stamp says so (to within the call).
  EXPECT_LE(s.wall_ns, before - 4'000'000);
  EXPECT_GE(s.wall_ns, before - 50'000'000);
  // A ROS 2 publisher's header: no handflow stamp, frame -1.
  std_msgs_msg_dds__Header_ ros{{7, 5}, const_cast<char*>("map")};
  const Stamp r = read_header(ros);
  EXPECT_EQ(r.frame, -1);
  EXPECT_EQ(r.frame_id, "map");
  EXPECT_EQ(r.wall_ns, 7'000'000'005);
}

TEST(DdsTypes, DomainFromRosDomainId) {
  EXPECT_EQ(resolve_domain(17, "n"), 17u);
  setenv("ROS_DOMAIN_ID", "42", 1);
  EXPECT_EQ(resolve_domain(-1, "n"), 42u);
  setenv("ROS_DOMAIN_ID", "300", 1);
  try {
    resolve_domain(-1, "pub");
    FAIL() << "ROS_DOMAIN_ID=300 was taken";
  } catch (const hf::RuntimeError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("node 'pub'"), std::string::npos) << m;
    EXPECT_NE(m.find("parameter 'domain'"), std::string::npos) << m;
    EXPECT_NE(m.find("ROS_DOMAIN_ID='300'"), std::string::npos) << m;
  }
  unsetenv("ROS_DOMAIN_ID");
  EXPECT_EQ(resolve_domain(-1, "n"), 0u);
}

// Image_ through Cyclone's serializer and back: every field in place, the registered type name
// (what a ROS 2 reader matches on) is ROS 2's.
TEST(DdsTypes, ImageRoundTripsThroughCyclone) {
  // Loopback only (CI may have no other network); domain 230, which the e2e tests never use.
  setenv("CYCLONEDDS_URI",
         ("file://" + std::string(HANDFLOW_SOURCE_DIR) + "/plugins/dds/cyclonedds_loopback.xml")
             .c_str(),
         1);
  auto pp = participant(230);
  Entity topic(check_rc(
      dds_create_topic(pp->get(), descriptor(Kind::image), "rt/test/roundtrip", nullptr, nullptr),
      "topic"));
  char name[128] = {};
  ASSERT_GT(dds_get_type_name(topic.get(), name, sizeof name), 0);
  EXPECT_STREQ(name, "sensor_msgs::msg::dds_::Image_");
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
  Entity reader(check_rc(dds_create_reader(pp->get(), topic.get(), q, nullptr), "reader"));
  Entity writer(check_rc(dds_create_writer(pp->get(), topic.get(), q, nullptr), "writer"));
  dds_delete_qos(q);
  unsigned char pixels[2 * 3 * 3];
  for (unsigned i = 0; i < sizeof pixels; ++i) pixels[i] = static_cast<unsigned char>(7 * i);
  sensor_msgs_msg_dds__Image_ msg{};
  fill_header(msg.header, hf::Timestamp{9, steady_now_ns(), 0.3}, "cam");
  msg.height = 2, msg.width = 3, msg.step = 9, msg.is_bigendian = 0;
  msg.encoding = const_cast<char*>("bgr8");
  msg.data._buffer = pixels;
  msg.data._length = msg.data._maximum = sizeof pixels;
  ASSERT_EQ(dds_write(writer.get(), &msg), DDS_RETCODE_OK);
  free_header(msg.header);
  void* s[1] = {nullptr};
  dds_sample_info_t info;
  int n = 0;
  for (int tries = 0; tries < 200 && n == 0; ++tries) {
    n = dds_take(reader.get(), s, &info, 1, 1);
    if (n == 0) dds_sleepfor(DDS_MSECS(5));
  }
  ASSERT_EQ(n, 1);
  const auto& got = *static_cast<const sensor_msgs_msg_dds__Image_*>(s[0]);
  EXPECT_EQ(got.height, 2u);
  EXPECT_EQ(got.width, 3u);
  EXPECT_EQ(got.step, 9u);
  EXPECT_STREQ(got.encoding, "bgr8");
  ASSERT_EQ(got.data._length, sizeof pixels);
  EXPECT_EQ(std::memcmp(got.data._buffer, pixels, sizeof pixels), 0);
  const Stamp st = read_header(got.header);
  EXPECT_EQ(st.frame, 9);
  EXPECT_EQ(st.media_s, 0.3);
  EXPECT_EQ(st.frame_id, "cam");
  dds_return_loan(reader.get(), s, n);
}

}  // namespace
