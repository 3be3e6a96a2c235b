#include "ebug/daemon/live_server.h"

#include <httplib.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <random>
#include <stdexcept>
#include <thread>

#include "ebug/daemon/daemon_config.h"
#include "ebug/daemon/web_assets.h"

namespace ebug::basestation::daemon {
namespace {

using nlohmann::json;

constexpr const char* kTokenHeader = "X-Ebug-Token";
constexpr size_t kMaxControlBodyBytes = 4096;
constexpr uint32_t kKeepAliveCommentMs = 1000;  // a stream with no news still writes: a gone client shows
constexpr size_t kReplayTrailFrames = 600;      // live.js's TRAIL_POINTS
constexpr int kOtherRequestThreads = 4;         // beside the streams: page, JSON, controls

void reply_json(httplib::Response& res, int status, const json& body) {
  res.status = status;
  res.set_header("Cache-Control", "no-store");
  res.set_content(body.dump(), "application/json");
}

void reply_error(httplib::Response& res, int status, const std::string& problem) {
  reply_json(res, status, json{{"error", problem}});
}

// A control request's body as a command, or the problem with it.
std::optional<LiveCommand> parse_control(const std::string& body, std::string* problem) {
  const json request = json::parse(body, nullptr, false);
  if (request.is_discarded() || !request.is_object()) {
    *problem = "the body is not a JSON object";
    return std::nullopt;
  }
  const auto action = request.find("action");
  if (action == request.end() || !action->is_string()) {
    *problem = "no \"action\" (one of stop, pause, resume, key, shape)";
    return std::nullopt;
  }
  const std::string name = action->get<std::string>();
  LiveCommand command;
  if (name == "stop") {
    command.kind = LiveCommandKind::kStop;
  } else if (name == "pause") {
    command.kind = LiveCommandKind::kPause;
  } else if (name == "resume") {
    command.kind = LiveCommandKind::kResume;
  } else if (name == "key") {
    command.kind = LiveCommandKind::kKey;
    const auto key = request.find("key");
    static const std::string kKeys[] = {"up", "down", "left", "right", "space"};
    if (key == request.end() || !key->is_string() ||
        std::find(std::begin(kKeys), std::end(kKeys), key->get<std::string>()) == std::end(kKeys)) {
      *problem = "\"key\" must be one of up, down, left, right, space";
      return std::nullopt;
    }
    command.key = key->get<std::string>();
  } else if (name == "shape") {
    command.kind = LiveCommandKind::kShape;
    const auto shape = request.find("shape");
    const std::optional<core::ShapeKind> kind = shape != request.end() && shape->is_string()
                                                    ? shape_from_option(shape->get<std::string>())
                                                    : std::nullopt;
    if (!kind) {
      *problem = "\"shape\" must be one of line, triangle, right-triangle";
      return std::nullopt;
    }
    command.shape = *kind;
  } else {
    *problem = "unknown action \"" + name + "\" (one of stop, pause, resume, key, shape)";
    return std::nullopt;
  }
  return command;
}

}  // namespace

std::string new_session_token() {
  std::random_device random;  // /dev/urandom (getrandom) with libstdc++ on Linux
  static const char kHex[] = "0123456789abcdef";
  std::string token;
  for (int i = 0; i < 4; ++i) {
    const uint32_t word = random();
    for (int nibble = 0; nibble < 8; ++nibble) token.push_back(kHex[(word >> (4 * nibble)) & 0xFu]);
  }
  return token;
}

bool token_matches(std::string_view given, std::string_view expected) {
  // The length is no secret (always 32); the contents are compared without an early exit.
  if (given.size() != expected.size() || expected.empty()) return false;
  unsigned char difference = 0;
  for (size_t i = 0; i < expected.size(); ++i)
    difference |= static_cast<unsigned char>(given[i] ^ expected[i]);
  return difference == 0;
}

struct LiveServer::Impl {
  Impl(LiveFeed& feed_in, std::string arena, LiveServerSettings settings_in)
      : feed(feed_in), arena_json(std::move(arena)), settings(std::move(settings_in)) {}

  void routes();
  void replay_routes();
  void stream(httplib::Response& res);
  bool stream_chunk(httplib::DataSink& sink, uint64_t* sent_sequence);

  LiveFeed& feed;
  std::string arena_json;
  LiveServerSettings settings;
  httplib::Server server;
  std::thread thread;
  std::atomic<bool> listening_done{false};
  std::atomic<bool> stopping{false};
  std::atomic<int> streams{0};
  int port = 0;
};

void LiveServer::Impl::routes() {
  for (const WebAsset& asset : web_assets()) {
    const std::string body(reinterpret_cast<const char*>(asset.bytes.data()), asset.bytes.size());
    const std::string type = asset.content_type;
    auto serve = [body, type](const httplib::Request&, httplib::Response& res) {
      res.set_content(body, type);
    };
    server.Get(asset.path, serve);
    if (std::string_view(asset.path) == "/index.html") server.Get("/", serve);
  }
  server.Get("/arena.json", [this](const httplib::Request&, httplib::Response& res) {
    res.set_header("Cache-Control", "no-store");
    res.set_content(arena_json, "application/json");
  });
  if (settings.replay) return replay_routes();
  server.Get("/snapshot.json", [this](const httplib::Request&, httplib::Response& res) {
    const std::shared_ptr<const LiveSnapshot> latest = feed.latest();
    if (!latest) return reply_error(res, 503, "no snapshot yet: the run has not started");
    res.set_header("Cache-Control", "no-store");
    res.set_content(live_snapshot_json(*latest), "application/json");
  });
  server.Get("/events", [this](const httplib::Request&, httplib::Response& res) { stream(res); });
  server.Post("/control", [this](const httplib::Request& req, httplib::Response& res) {
    if (!token_matches(req.get_header_value(kTokenHeader), settings.token)) {
      return reply_error(res, 403,
                         "the controls need the session token that ebug-basestation printed at start "
                         "(open the page with #token=...)");
    }
    std::string problem;
    const std::optional<LiveCommand> command = parse_control(req.body, &problem);
    if (!command) return reply_error(res, 400, problem);
    feed.push_command(*command);
    reply_json(res, 202, json{{"accepted", true}});
  });
  server.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
    // Only the statuses nothing else gave a body: 404 for an unknown path, 400 for a bad request.
    if (!res.body.empty()) return;
    if (res.status == 404) {
      reply_error(res, 404, "no such page: " + req.path);
    } else {
      reply_error(res, res.status, "the request was refused (" + std::to_string(res.status) + ")");
    }
  });
}

void LiveServer::Impl::replay_routes() {
  const SessionReplay& replay = *settings.replay;
  server.Get("/replay.json", [&replay](const httplib::Request&, httplib::Response& res) {
    json times = json::array();
    for (const LiveSnapshot& snapshot : replay.snapshots) times.push_back(snapshot.time_ms);
    reply_json(res, 200,
               json{{"frames", replay.snapshots.size()},
                    {"times_ms", std::move(times)},
                    {"log", replay.log_summary}});
  });
  server.Get("/replay/frame", [&replay](const httplib::Request& req, httplib::Response& res) {
    const std::string text = req.get_param_value("index");
    size_t index = 0;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), index);
    if (text.empty() || error != std::errc() || end != text.data() + text.size())
      return reply_error(res, 400, "index must be a whole number in [0 .. frames - 1] (/replay.json)");
    if (index >= replay.snapshots.size())
      return reply_error(res, 404,
                         "no frame " + text + ": the replay has " + std::to_string(replay.snapshots.size()));
    res.set_header("Cache-Control", "no-store");
    res.set_content(live_snapshot_json(replay.snapshots[index]), "application/json");
  });
  // Where each robot was tracked in the frames before a seek's, for its trail.
  server.Get("/replay/trails", [&replay](const httplib::Request& req, httplib::Response& res) {
    const std::string text = req.get_param_value("index");
    size_t index = 0;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), index);
    if (text.empty() || error != std::errc() || end != text.data() + text.size() ||
        index >= replay.snapshots.size())
      return reply_error(res, 400, "index must be a whole number in [0 .. frames - 1] (/replay.json)");
    json robots = json::object();
    for (size_t i = index >= kReplayTrailFrames ? index + 1 - kReplayTrailFrames : 0; i <= index; ++i) {
      for (const LiveRobot& robot : replay.snapshots[i].robots) {
        if (robot.pose)
          robots[std::to_string(robot.robot_id)].push_back({robot.pose->x_mm, robot.pose->y_mm});
      }
    }
    reply_json(res, 200, json{{"robots", std::move(robots)}});
  });
  server.Post("/control", [](const httplib::Request&, httplib::Response& res) {
    reply_error(res, 409,
                "this is a replay of a session log (ebug-basestation view): there is nothing to drive");
  });
}

bool LiveServer::Impl::stream_chunk(httplib::DataSink& sink, uint64_t* sent_sequence) {
  auto waited_ms = uint32_t{0};
  while (!stopping.load()) {
    if (feed.published() != *sent_sequence) {
      const std::shared_ptr<const LiveSnapshot> latest = feed.latest();
      *sent_sequence = latest->sequence;
      const std::string message = "data: " + live_snapshot_json(*latest) + "\n\n";
      return sink.write(message.data(), message.size());
    }
    if (waited_ms >= kKeepAliveCommentMs) {
      static const std::string kComment = ": waiting for the run\n\n";
      return sink.write(kComment.data(), kComment.size());
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(settings.push_period_ms));
    waited_ms += settings.push_period_ms;
  }
  return false;
}

void LiveServer::Impl::stream(httplib::Response& res) {
  if (streams.fetch_add(1) >= settings.max_streams) {
    streams.fetch_sub(1);
    return reply_error(res, 503,
                       "too many live views open (" + std::to_string(settings.max_streams) + "): close one");
  }
  res.set_header("Cache-Control", "no-store");
  auto sent_sequence = std::make_shared<uint64_t>(0);
  auto first = std::make_shared<bool>(true);
  res.set_chunked_content_provider(
      "text/event-stream",
      [this, sent_sequence, first](size_t, httplib::DataSink& sink) {
        if (*first) {
          *first = false;
          // The browser reconnects after this long if the stream breaks (the daemon restarted).
          static const std::string kRetry = "retry: 1000\n\n";
          if (!sink.write(kRetry.data(), kRetry.size())) return false;
        }
        // What is new, at most one message per push period and never more than the loop published.
        return stream_chunk(sink, sent_sequence.get());
      },
      [this](bool) { streams.fetch_sub(1); });
}

LiveServer::LiveServer(LiveFeed& feed, std::string arena_json, LiveServerSettings settings)
    : impl_(std::make_unique<Impl>(feed, std::move(arena_json), std::move(settings))) {
  Impl& impl = *impl_;
  const int threads = impl.settings.max_streams + kOtherRequestThreads;
  impl.server.new_task_queue = [threads] { return new httplib::ThreadPool(static_cast<size_t>(threads)); };
  impl.server.set_payload_max_length(kMaxControlBodyBytes);
  impl.server.set_read_timeout(2, 0);   // requests are small; one that stalls (or announces a huge body) goes
  impl.server.set_write_timeout(2, 0);  // a client that stops reading ends its stream
  impl.server.set_keep_alive_timeout(2);
  // Not httplib's default options, which add SO_REUSEPORT: a second daemon on the same port must fail.
  impl.server.set_socket_options([](socket_t socket) {
    const int yes = 1;
    ::setsockopt(socket, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  impl.routes();
  const WebAddress& address = impl.settings.address;
  if (address.port == 0) {
    impl.port = impl.server.bind_to_any_port(address.host);
  } else if (impl.server.bind_to_port(address.host, address.port)) {
    impl.port = address.port;
  } else {
    impl.port = -1;
  }
  if (impl.port <= 0) {
    throw std::runtime_error("--web " + web_address_text(address.host, address.port) +
                             ": cannot listen there (address in use, or not an address of this host)");
  }
  impl.thread = std::thread([&impl] {
    impl.server.listen_after_bind();
    impl.listening_done.store(true);
  });
}

LiveServer::~LiveServer() {
  Impl& impl = *impl_;
  impl.stopping.store(true);
  // stop() only reaches a server that has started listening.
  while (!impl.server.is_running() && !impl.listening_done.load())
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  impl.server.stop();
  impl.thread.join();
}

int LiveServer::port() const {
  return impl_->port;
}

int LiveServer::open_streams() const {
  return impl_->streams.load();
}

}  // namespace ebug::basestation::daemon
