// fzm-foxglove's core without DDS: the protocol's messages, a client's
// subscription table, the channel table, walls and scene, and the server
// itself talking to a Boost.Beast client over 127.0.0.1.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>
#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include "fzm/logger/foxglove/channels.hpp"
#include "fzm/logger/foxglove/protocol.hpp"
#include "fzm/logger/foxglove/scene.hpp"
#include "fzm/logger/foxglove/server.hpp"
#include "fzm/logger/foxglove/web.hpp"

namespace fzm::logger::foxglove {
namespace {

namespace fs = std::filesystem;

TEST(FoxgloveProtocol, ServerInfoAndAdvertiseAreTheSpecsJson) {
  const auto info = YAML::Load(server_info_json("fzm-foxglove", "42", {{"domain", "7"}}));
  EXPECT_EQ(info["op"].as<std::string>(), "serverInfo");
  EXPECT_EQ(info["name"].as<std::string>(), "fzm-foxglove");
  EXPECT_EQ(info["capabilities"].size(), 0U);
  EXPECT_EQ(info["sessionId"].as<std::string>(), "42");
  EXPECT_EQ(info["metadata"]["domain"].as<std::string>(), "7");
  const auto adv = YAML::Load(advertise_json(
      {{3, "fzm/sim/clock", "cdr", "fzm::msg::Clock", "module fzm { \"quoted\"\n };", "omgidl"}}));
  EXPECT_EQ(adv["op"].as<std::string>(), "advertise");
  ASSERT_EQ(adv["channels"].size(), 1U);
  const auto c = adv["channels"][0];
  EXPECT_EQ(c["id"].as<int>(), 3);
  EXPECT_EQ(c["topic"].as<std::string>(), "fzm/sim/clock");
  EXPECT_EQ(c["encoding"].as<std::string>(), "cdr");
  EXPECT_EQ(c["schemaName"].as<std::string>(), "fzm::msg::Clock");
  EXPECT_EQ(c["schema"].as<std::string>(), "module fzm { \"quoted\"\n };");
  EXPECT_EQ(c["schemaEncoding"].as<std::string>(), "omgidl");
  const auto st = YAML::Load(status_json(StatusLevel::kError, "no"));
  EXPECT_EQ(st["level"].as<int>(), 2);
}

TEST(FoxgloveProtocol, MessageDataFrameIsLittleEndian) {
  const std::uint8_t payload[] = {0xAA, 0xBB};
  const auto f = message_data_frame(0x01020304U, 0x1122334455667788ULL, payload, 2);
  ASSERT_EQ(f.size(), 15U);
  const std::string expected("\x01\x04\x03\x02\x01\x88\x77\x66\x55\x44\x33\x22\x11\xAA\xBB", 15);
  EXPECT_EQ(f, expected);
}

TEST(FoxgloveProtocol, ParsesSubscribeAndUnsubscribeAndRefusesTheRest) {
  const auto sub = parse_client_message(
      R"({"op":"subscribe","subscriptions":[{"id":0,"channelId":3},{"id":1,"channelId":5}]})");
  ASSERT_TRUE(std::holds_alternative<SubscribeOp>(sub));
  const auto& s = std::get<SubscribeOp>(sub).subscriptions;
  ASSERT_EQ(s.size(), 2U);
  EXPECT_EQ(s[1].id, 1U);
  EXPECT_EQ(s[1].channel, 5U);
  const auto unsub = parse_client_message(R"({"op":"unsubscribe","subscriptionIds":[0, 1]})");
  ASSERT_TRUE(std::holds_alternative<UnsubscribeOp>(unsub));
  EXPECT_EQ(std::get<UnsubscribeOp>(unsub).ids, (std::vector<std::uint32_t>{0, 1}));
  const auto other = parse_client_message(R"({"op":"getParameters","parameterNames":[]})");
  ASSERT_TRUE(std::holds_alternative<UnsupportedOp>(other));
  EXPECT_EQ(std::get<UnsupportedOp>(other).op, "getParameters");
  for (const char* bad : {"", "[1]", "{\"x\":1}", "{\"op\":\"subscribe\"}", "{not json",
                          R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":3}]})",
                          R"({"op":"subscribe","subscriptions":[{"id":1.5,"channelId":3}]})",
                          R"({"op":"unsubscribe","subscriptionIds":[4294967296]})"}) {
    EXPECT_TRUE(std::holds_alternative<MalformedMessage>(parse_client_message(bad))) << bad;
  }
}

TEST(FoxgloveProtocol, SubscriptionsRefuseUnknownChannelsReusedIdsAndSecondSubscriptions) {
  const std::vector<Channel> channels{{1, "a", "cdr", "A", "", "omgidl"}, {2, "b", "cdr", "B", "", "omgidl"}};
  Subscriptions s;
  EXPECT_TRUE(s.subscribe({{{10, 1}}}, channels).empty());
  EXPECT_EQ(s.subscribe({{{11, 9}}}, channels).size(), 1U);  // no channel 9
  EXPECT_EQ(s.subscribe({{{10, 2}}}, channels).size(), 1U);  // id 10 in use
  EXPECT_EQ(s.subscribe({{{12, 1}}}, channels).size(), 1U);  // channel 1 already subscribed
  EXPECT_EQ(s.for_channel(1), 10U);
  EXPECT_FALSE(s.for_channel(2).has_value());
  EXPECT_TRUE(s.unsubscribe({{10}}).empty());
  EXPECT_FALSE(s.for_channel(1).has_value());
  EXPECT_EQ(s.unsubscribe({{10}}).size(), 1U);
  EXPECT_TRUE(s.subscribe({{{10, 2}}}, channels).empty());  // an id may be reused after unsubscribing
  EXPECT_EQ(s.size(), 1U);
}

TEST(FoxgloveChannels, CatalogueTopicsAreCdrWithTheirIdlThenTheScene) {
  const std::vector<TopicInfo> topics{{"fzm/x", "fzm::msg::X"}, {"fzm/y", "fzm::msg::Y"}};
  const std::vector<TypeInfo> types{{"fzm::msg::Y", "y.idl", "IDL Y"}, {"fzm::msg::X", "x.idl", "IDL X"}};
  const auto t = channel_table(topics, types);
  ASSERT_EQ(t.channels.size(), 4U);
  EXPECT_EQ(t.channels[0].id, 1U);
  EXPECT_EQ(t.channels[1].topic, "fzm/y");
  EXPECT_EQ(t.channels[1].schema, "IDL Y");
  EXPECT_EQ(t.channels[1].encoding, "cdr");
  EXPECT_EQ(t.channels[1].schema_encoding, "omgidl");
  EXPECT_EQ(t.scene, 3U);
  EXPECT_EQ(t.channels[2].schema_name, "foxglove.SceneUpdate");
  EXPECT_EQ(YAML::Load(t.channels[2].schema)["title"].as<std::string>(), "foxglove.SceneUpdate");
  EXPECT_EQ(YAML::Load(t.channels[3].schema)["title"].as<std::string>(), "foxglove.PointCloud");
  EXPECT_THROW(channel_table(topics, {types[0]}), std::invalid_argument);
}

// ---- the scene

Value f64(double v) {
  Value x;
  x.kind = Value::Kind::kFloat;
  x.primitive = Primitive::kFloat64;
  x.f = v;
  return x;
}
Value text(const std::string& s, Value::Kind kind = Value::Kind::kString) {
  Value x;
  x.kind = kind;
  x.s = s;
  return x;
}
Value boolean(bool b) {
  Value x;
  x.kind = Value::Kind::kBool;
  x.b = b;
  return x;
}
Value record(std::vector<std::pair<std::string, Value>> fields) {
  Value x;
  x.kind = Value::Kind::kStruct;
  x.fields = std::move(fields);
  return x;
}
Value seq(std::vector<Value> items) {
  Value x;
  x.kind = Value::Kind::kSequence;
  x.items = std::move(items);
  return x;
}
Value pose(double x, double y, double t) {
  return record({{"x_m", f64(x)}, {"y_m", f64(y)}, {"theta_rad", f64(t)}});
}

fs::path temp_dir(const std::string& name) {
  auto d = fs::temp_directory_path() / ("fzm-foxglove-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(FoxgloveScene, WallsComeFromTheScenarioOrTheWorldFileItNames) {
  const auto dir = temp_dir("walls");
  std::ofstream(dir / "world.yaml") << "wall_thickness_m: 0.2\nwall_height_m: 2\nwalls:\n"
                                       "  - {id: a, from: [0, 0], to: [4, 0]}\n"
                                       "  - {id: b, from: [4, 0], to: [4, 3], thickness_m: 0.3}\n";
  std::ofstream(dir / "scenario.yaml") << "name: s\nworld: world.yaml\n";
  std::ofstream(dir / "inline.yaml")
      << "name: s\nworld:\n  walls:\n    - {id: c, from: [1, 1], to: [1, 2]}\n";
  std::ofstream(dir / "broken.yaml") << "world:\n  walls:\n    - {id: d, from: [1], to: [1, 2]}\n";
  const auto walls = load_walls(dir / "scenario.yaml");
  ASSERT_EQ(walls.size(), 2U);
  EXPECT_EQ(walls[0].id, "a");
  EXPECT_DOUBLE_EQ(walls[0].thickness_m, 0.2);
  EXPECT_DOUBLE_EQ(walls[0].height_m, 2.0);
  EXPECT_DOUBLE_EQ(walls[1].thickness_m, 0.3);
  EXPECT_DOUBLE_EQ(walls[1].y1, 3.0);
  const auto inline_walls = load_walls(dir / "inline.yaml");
  ASSERT_EQ(inline_walls.size(), 1U);
  EXPECT_DOUBLE_EQ(inline_walls[0].thickness_m, 0.1);  // the simulator's default
  EXPECT_THROW(load_walls(dir / "broken.yaml"), std::runtime_error);
  EXPECT_THROW(load_walls(dir / "missing.yaml"), std::runtime_error);
  fs::remove_all(dir);
}

TEST(FoxgloveScene, EntitiesFollowTheSamples) {
  Scene scene({{"w", 0, 0, 4, 0, 0.1, 1.0}});
  EXPECT_TRUE(Scene::wants("fzm/mobile/state"));
  EXPECT_FALSE(Scene::wants("fzm/system/heartbeat"));
  // Before any sample: the walls only.
  auto full = YAML::Load(scene.full_scene_json(1'500'000'000));
  ASSERT_EQ(full["entities"].size(), 1U);
  EXPECT_EQ(full["entities"][0]["id"].as<std::string>(), "walls");
  EXPECT_EQ(full["entities"][0]["frame_id"].as<std::string>(), "world");
  EXPECT_EQ(full["entities"][0]["timestamp"]["sec"].as<int>(), 1);
  EXPECT_EQ(full["entities"][0]["timestamp"]["nsec"].as<int>(), 500000000);
  const auto wall = full["entities"][0]["cubes"][0];
  EXPECT_DOUBLE_EQ(wall["pose"]["position"]["x"].as<double>(), 2.0);
  EXPECT_DOUBLE_EQ(wall["size"]["x"].as<double>(), 4.1);  // the length plus the thickness: corners meet

  auto changed =
      scene.update("fzm/mobile/state", record({{"robot_id", text("r1")}, {"pose", pose(1, 2, 0)}}));
  EXPECT_EQ(changed.entities, (std::vector<std::string>{"robot/r1"}));
  auto upd = YAML::Load(scene.scene_update_json(changed.entities, 0));
  const auto robot = upd["entities"][0];
  EXPECT_EQ(robot["id"].as<std::string>(), "robot/r1");
  EXPECT_DOUBLE_EQ(robot["cylinders"][0]["pose"]["position"]["y"].as<double>(), 2.0);
  EXPECT_DOUBLE_EQ(robot["cylinders"][0]["size"]["x"].as<double>(), 0.7);  // the default radius 0.35
  EXPECT_EQ(robot["metadata"][0]["key"].as<std::string>(), "step");  // the state's step (0 here: none given)
  EXPECT_EQ(robot["metadata"][0]["value"].as<std::string>(), "0");

  // A box, a cylinder, a closed door and an open one.
  const auto box = record({{"id", text("box")},
                           {"shape", text("SHAPE_BOX", Value::Kind::kEnum)},
                           {"pose", pose(6, 5, 0)},
                           {"size_x_m", f64(1.2)},
                           {"size_y_m", f64(0.6)},
                           {"height_m", f64(0.8)},
                           {"moving", boolean(false)}});
  const auto can = record({{"id", text("can")},
                           {"shape", text("SHAPE_CYLINDER", Value::Kind::kEnum)},
                           {"pose", pose(2, 2, 0)},
                           {"radius_m", f64(0.25)},
                           {"height_m", f64(0.9)}});
  const auto closed =
      record({{"id", text("D7")}, {"pose", pose(3, 3, 0)}, {"width_m", f64(0.9)}, {"open", boolean(false)}});
  const auto open =
      record({{"id", text("D4")}, {"pose", pose(3, 4, 0)}, {"width_m", f64(0.9)}, {"open", boolean(true)}});
  changed = scene.update("fzm/sim/world",
                         record({{"obstacles", seq({box, can})}, {"gateways", seq({closed, open})}}));
  upd = YAML::Load(scene.scene_update_json(changed.entities, 0));
  ASSERT_EQ(upd["entities"].size(), 2U);
  EXPECT_EQ(upd["entities"][0]["cubes"].size(), 1U);
  EXPECT_DOUBLE_EQ(upd["entities"][0]["cubes"][0]["pose"]["position"]["z"].as<double>(), 0.4);
  EXPECT_EQ(upd["entities"][0]["cylinders"].size(), 1U);
  EXPECT_EQ(upd["entities"][1]["cubes"].size(), 1U);  // the closed door only

  // A scan: beams from the ring, +inf dropped.
  Value r1 = f64(1.0), inf = f64(std::numeric_limits<double>::infinity());
  r1.primitive = inf.primitive = Primitive::kFloat32;
  changed = scene.update("fzm/mobile/scan", record({{"robot_id", text("r1")},
                                                    {"angle_min_rad", f64(0)},
                                                    {"angle_increment_rad", f64(M_PI / 2)},
                                                    {"ranges_m", seq({r1, inf, r1})}}));
  EXPECT_TRUE(changed.scan);
  const auto cloud = YAML::Load(scene.scan_json(0));
  EXPECT_EQ(cloud["point_stride"].as<int>(), 12);
  EXPECT_EQ(cloud["data"].as<std::string>().size(), 32U);  // 2 points x 12 bytes = 24 bytes, base64

  // A plan through the map's sector frames; a local goal.
  scene.update("fzm/map/topological",
               record({{"sectors", seq({record({{"id", text("C1")}, {"frame", pose(10, 0, M_PI / 2)}})})}}));
  const auto step = record({{"object_id", text("J1")}, {"sector", text("C1")}, {"target", pose(2, 0, 0)}});
  changed = scene.update("fzm/mission/plan", record({{"robot_id", text("r1")}, {"steps", seq({step})}}));
  upd = YAML::Load(scene.scene_update_json(changed.entities, 0));
  const auto plan = upd["entities"][0]["lines"][0]["points"];
  ASSERT_EQ(plan.size(), 2U);  // from the robot to the step's target
  EXPECT_NEAR(plan[1]["x"].as<double>(), 10.0, 1e-12);
  EXPECT_NEAR(plan[1]["y"].as<double>(), 2.0, 1e-12);
  changed =
      scene.update("fzm/nav/local_goal", record({{"robot_id", text("r1")},
                                                 {"position", record({{"x_m", f64(9)}, {"y_m", f64(1)}})},
                                                 {"tolerance_m", f64(0.3)},
                                                 {"active", boolean(true)}}));
  EXPECT_EQ(changed.entities, (std::vector<std::string>{"goal/r1"}));
  full = YAML::Load(scene.full_scene_json(0));
  std::vector<std::string> ids;
  for (const auto& e : full["entities"]) ids.push_back(e["id"].as<std::string>());
  EXPECT_EQ(ids,
            (std::vector<std::string>{"walls", "obstacles", "gateways", "robot/r1", "plan/r1", "goal/r1"}));

  // The mission's status: a text above the robot, its fields as metadata;
  // it moves with the robot.
  EXPECT_TRUE(Scene::wants("fzm/mission/status"));
  changed =
      scene.update("fzm/mission/status", record({{"robot_id", text("r1")},
                                                 {"state", text("MISSION_EXECUTING", Value::Kind::kEnum)},
                                                 {"current_step", f64(2)},
                                                 {"step_count", f64(5)},
                                                 {"current_sector", text("C1")},
                                                 {"reason", text("")}}));
  EXPECT_EQ(changed.entities, (std::vector<std::string>{"mission/r1"}));
  upd = YAML::Load(scene.scene_update_json(changed.entities, 0));
  const auto mission = upd["entities"][0];
  EXPECT_EQ(mission["texts"][0]["text"].as<std::string>(), "EXECUTING 2/5");
  EXPECT_DOUBLE_EQ(mission["texts"][0]["pose"]["position"]["x"].as<double>(), 1.0);
  std::map<std::string, std::string> meta;
  for (const auto& kv : mission["metadata"])
    meta[kv["key"].as<std::string>()] = kv["value"].as<std::string>();
  EXPECT_EQ(meta["state"], "EXECUTING");
  EXPECT_EQ(meta["steps"], "5");
  EXPECT_EQ(meta["sector"], "C1");
  changed = scene.update("fzm/mobile/state", record({{"robot_id", text("r1")}, {"pose", pose(3, 2, 0)}}));
  EXPECT_EQ(changed.entities, (std::vector<std::string>{"robot/r1", "mission/r1"}));
}

TEST(FoxgloveScene, AnArmIsItsLinksFromItsDescriptionAndJoints) {
  Scene scene;
  const auto description = record({{"kind", text("ROBOT_ARM", Value::Kind::kEnum)},
                                   {"id", text("adept")},
                                   {"arm", record({{"base", pose(1, 1, 0)},
                                                   {"link_length_m", seq({f64(0.4), f64(0.3)})},
                                                   {"link_radius_m", f64(0.05)},
                                                   {"link_z_m", f64(0.2)}})}});
  EXPECT_EQ(scene.update("fzm/sim/robot_description", description).entities,
            (std::vector<std::string>{"arm/adept"}));
  const auto changed = scene.update(
      "fzm/arm/state",
      record({{"arm_id", text("adept")}, {"joint_position_rad", seq({f64(M_PI / 2), f64(-M_PI / 2)})}}));
  ASSERT_EQ(changed.entities, (std::vector<std::string>{"arm/adept"}));
  const auto arm = YAML::Load(scene.scene_update_json(changed.entities, 0))["entities"][0];
  ASSERT_EQ(arm["cubes"].size(), 2U);  // one box per link
  // Link 1 points up (+y) from the base, link 2 back along +x: the tip at (1.3, 1.4).
  EXPECT_NEAR(arm["cubes"][0]["pose"]["position"]["x"].as<double>(), 1.0, 1e-9);
  EXPECT_NEAR(arm["cubes"][0]["pose"]["position"]["y"].as<double>(), 1.2, 1e-9);
  EXPECT_NEAR(arm["spheres"][1]["pose"]["position"]["x"].as<double>(), 1.3, 1e-9);
  EXPECT_NEAR(arm["spheres"][1]["pose"]["position"]["y"].as<double>(), 1.4, 1e-9);
  EXPECT_NEAR(arm["cubes"][1]["size"]["x"].as<double>(), 0.3, 1e-12);
}

// ---- the server, with a Beast client on 127.0.0.1

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;

struct Client {
  asio::io_context io;
  websocket::stream<tcp::socket> ws{io};
  // Connects; throws beast::system_error when the handshake is refused.
  void connect(std::uint16_t port, const std::string& subprotocol) {
    tcp::resolver resolver(io);
    asio::connect(ws.next_layer(), resolver.resolve("127.0.0.1", std::to_string(port)));
    ws.set_option(websocket::stream_base::decorator([subprotocol](websocket::request_type& req) {
      if (!subprotocol.empty()) req.set(beast::http::field::sec_websocket_protocol, subprotocol);
    }));
    websocket::response_type res;
    ws.handshake(res, "127.0.0.1", "/");
    accepted_protocol = std::string(res[beast::http::field::sec_websocket_protocol]);
  }
  std::pair<std::string, bool> read() {
    beast::flat_buffer b;
    ws.read(b);
    return {beast::buffers_to_string(b.data()), ws.got_text()};
  }
  void send(const std::string& text) {
    ws.text(true);
    ws.write(asio::buffer(text));
  }
  std::string accepted_protocol;
};

bool eventually(const std::function<bool()>& condition) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (std::chrono::steady_clock::now() < end) {
    if (condition()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return condition();
}

TEST(FoxgloveServer, GreetsSubscribesForwardsAndUnsubscribes) {
  ServerOptions options;
  options.port = 0;
  options.session_id = "s1";
  const std::vector<Channel> channels{
      {1, "fzm/a", "cdr", "A", "struct A {};", "omgidl"},
      {2, "foxglove/scene", "json", "foxglove.SceneUpdate", "{}", "jsonschema"}};
  Server server(options, channels, [](std::uint32_t channel) -> std::optional<std::string> {
    if (channel == 2) return std::string("FIRST");
    return std::nullopt;
  });
  server.start();
  ASSERT_NE(server.port(), 0);
  Client c;
  c.connect(server.port(), "some.other, foxglove.websocket.v1");
  EXPECT_EQ(c.accepted_protocol, kSubprotocol);
  auto [info, info_text] = c.read();
  EXPECT_TRUE(info_text);
  EXPECT_EQ(YAML::Load(info)["op"].as<std::string>(), "serverInfo");
  auto [adv, adv_text] = c.read();
  EXPECT_EQ(YAML::Load(adv)["channels"].size(), 2U);
  EXPECT_EQ(server.stats().clients, 1U);

  c.send(R"({"op":"subscribe","subscriptions":[{"id":7,"channelId":1},{"id":8,"channelId":2}]})");
  // The scene's first message comes at once on subscribing.
  auto [first, first_text] = c.read();
  EXPECT_FALSE(first_text);
  ASSERT_EQ(first.size(), 13U + 5U);
  EXPECT_EQ(static_cast<unsigned char>(first[1]), 8U);
  EXPECT_EQ(first.substr(13), "FIRST");
  ASSERT_TRUE(eventually([&] { return server.has_subscribers(1); }));
  server.publish(1, 99, std::make_shared<const std::string>("\x00\x01\x02", 3));
  auto [data, data_text] = c.read();
  EXPECT_FALSE(data_text);
  EXPECT_EQ(data, std::string("\x01\x07\x00\x00\x00\x63\x00\x00\x00\x00\x00\x00\x00\x00\x01\x02", 16));

  // A refused subscription and an unknown op are answered with a status.
  c.send(R"({"op":"subscribe","subscriptions":[{"id":9,"channelId":44}]})");
  auto [st, st_text] = c.read();
  EXPECT_TRUE(st_text);
  EXPECT_EQ(YAML::Load(st)["op"].as<std::string>(), "status");
  EXPECT_EQ(YAML::Load(st)["level"].as<int>(), 2);

  c.send(R"({"op":"unsubscribe","subscriptionIds":[7]})");
  ASSERT_TRUE(eventually([&] { return !server.has_subscribers(1); }));
  EXPECT_TRUE(server.has_subscribers(2));
  c.ws.close(websocket::close_code::normal);
  ASSERT_TRUE(eventually([&] { return server.stats().clients == 0; }));
  EXPECT_FALSE(server.has_subscribers(2));
  EXPECT_EQ(server.stats().accepted, 1U);
  server.stop();
}

TEST(FoxgloveServer, ASlowClientLosesDataNotTheServersMemory) {
  ServerOptions options;
  options.port = 0;
  options.client_queue_bytes = 256 * 1024;
  Server server(options, {{1, "fzm/a", "cdr", "A", "", "omgidl"}});
  server.start();
  Client c;
  c.connect(server.port(), kSubprotocol);
  c.read();  // serverInfo
  c.read();  // advertise
  c.send(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":1}]})");
  ASSERT_TRUE(eventually([&] { return server.has_subscribers(1); }));
  // 64 MB offered to a client that reads nothing: the socket's buffers take
  // a few MB, the queue 256 kB, the rest is dropped and counted.
  const auto payload = std::make_shared<const std::string>(64 * 1024, 'x');
  for (int i = 0; i < 1024; ++i) server.publish(1, 1, payload);
  ASSERT_TRUE(eventually([&] { return server.stats().messages + server.stats().dropped == 1024; }));
  EXPECT_GT(server.stats().dropped, 800U);
  EXPECT_GT(server.stats().messages, 0U);
  // What was queued still arrives, in order, whole.
  const auto [first, text] = c.read();
  EXPECT_FALSE(text);
  EXPECT_EQ(first.size(), 13U + payload->size());
}

TEST(FoxgloveServer, RefusesClientsWithoutTheSubprotocol) {
  ServerOptions options;
  options.port = 0;
  Server server(options, {});
  server.start();
  Client c;
  EXPECT_THROW(c.connect(server.port(), ""), beast::system_error);
  ASSERT_TRUE(eventually([&] { return server.stats().rejected == 1; }));
  EXPECT_EQ(server.stats().accepted, 0U);
}

TEST(FoxgloveServer, ServesLoopbackByDefaultAndNamesABadAddress) {
  EXPECT_EQ(ServerOptions{}.address, "127.0.0.1");
  ServerOptions bad;
  bad.address = "not-an-address";
  try {
    Server s(bad, {});
    ADD_FAILURE() << "no error";
  } catch (const ServerError& e) {
    EXPECT_NE(std::string(e.what()).find("not-an-address"), std::string::npos);
  }
  ServerOptions a;
  a.port = 0;
  Server first(a, {});
  ServerOptions b;
  b.port = first.port();
  EXPECT_THROW(Server(b, {}), ServerError);  // the port is taken
}

// One plain HTTP request on 127.0.0.1: the status and the body.
std::pair<int, std::string> http_get(std::uint16_t port, const std::string& target,
                                     beast::http::verb verb = beast::http::verb::get) {
  asio::io_context io;
  tcp::socket socket(io);
  tcp::resolver resolver(io);
  asio::connect(socket, resolver.resolve("127.0.0.1", std::to_string(port)));
  beast::http::request<beast::http::empty_body> req(verb, target, 11);
  req.set(beast::http::field::host, "127.0.0.1");
  beast::http::write(socket, req);
  beast::flat_buffer b;
  beast::http::response<beast::http::string_body> res;
  beast::http::read(socket, b, res);
  return {static_cast<int>(res.result_int()), res.body()};
}

TEST(FoxgloveServer, ServesItsPageOverPlainHttpBesideTheWebSocket) {
  ServerOptions options;
  options.port = 0;
  options.files["/"] = {"text/html; charset=utf-8", "<p>page</p>"};
  options.files["/app.js"] = {"text/javascript", "let x = 1;"};
  Server server(options, {{1, "fzm/a", "cdr", "A", "", "omgidl"}});
  server.start();
  EXPECT_EQ(http_get(server.port(), "/"), (std::pair<int, std::string>{200, "<p>page</p>"}));
  EXPECT_EQ(http_get(server.port(), "/app.js?v=2").second, "let x = 1;");  // the query is not the path
  EXPECT_EQ(http_get(server.port(), "/nothing").first, 404);
  EXPECT_EQ(http_get(server.port(), "/", beast::http::verb::post).first, 400);
  EXPECT_EQ(server.stats().files, 2U);
  // The WebSocket on the same port is as before.
  Client c;
  c.connect(server.port(), kSubprotocol);
  EXPECT_EQ(YAML::Load(c.read().first)["op"].as<std::string>(), "serverInfo");
}

TEST(FoxgloveServer, CountsTheClientsSubscribedToEveryChannel) {
  ServerOptions options;
  options.port = 0;
  Server server(options, {{1, "fzm/a", "cdr", "A", "", "omgidl"}, {2, "fzm/b", "cdr", "B", "", "omgidl"}});
  server.start();
  Client c;
  c.connect(server.port(), kSubprotocol);
  c.read();  // serverInfo
  c.read();  // advertise
  c.send(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":1}]})");
  ASSERT_TRUE(eventually([&] { return server.has_subscribers(1); }));
  EXPECT_EQ(server.stats().complete, 0U);  // one channel of two
  c.send(R"({"op":"subscribe","subscriptions":[{"id":2,"channelId":2}]})");
  ASSERT_TRUE(eventually([&] { return server.stats().complete == 1; }));
  c.send(R"({"op":"unsubscribe","subscriptionIds":[1]})");
  ASSERT_TRUE(eventually([&] { return server.stats().complete == 0; }));
  c.send(R"({"op":"subscribe","subscriptions":[{"id":3,"channelId":1}]})");
  ASSERT_TRUE(eventually([&] { return server.stats().complete == 1; }));
  c.ws.close(websocket::close_code::normal);
  ASSERT_TRUE(eventually([&] { return server.stats().clients == 0; }));
  EXPECT_EQ(server.stats().complete, 0U);
}

TEST(FoxgloveWeb, ThePageIsCompiledInWithItsScriptAndStyle) {
  const auto& files = web_files();
  ASSERT_EQ(files.size(), 3U);
  EXPECT_EQ(files[0].path, "/");
  EXPECT_NE(files[0].body.find("app.js"), std::string_view::npos);
  EXPECT_NE(files[0].body.find("style.css"), std::string_view::npos);
  EXPECT_NE(files[1].body.find("foxglove.websocket.v1"), std::string_view::npos);
  EXPECT_FALSE(files[2].body.empty());
}

}  // namespace
}  // namespace fzm::logger::foxglove
