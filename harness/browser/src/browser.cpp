#include "shadecheck/browser.h"

#include "chromium.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <limits>
#include <utility>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "shadecheck/errors.h"
#include "shadecheck/process.h"

namespace shadecheck::browser_text {
extern const char* const kCaptureJs;
}

namespace shadecheck {

namespace fs = std::filesystem;
using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

const char* page_status_name(PageStatus s) {
  switch (s) {
    case PageStatus::drawn: return "drawn";
    case PageStatus::js_exception: return "js-exception";
    case PageStatus::no_webgl: return "no-webgl";
    case PageStatus::nothing_drawn: return "nothing-drawn";
    case PageStatus::too_few_frames: return "too-few-frames";
    case PageStatus::timeout: return "timeout";
    case PageStatus::browser_error: return "browser-error";
  }
  return "?";
}

const CapturedUniform* CapturedDraw::uniform(const std::string& name) const {
  for (const CapturedUniform& u : uniforms)
    if (u.name == name) return &u;
  return nullptr;
}
const CapturedAttribute* CapturedDraw::attribute(const std::string& name) const {
  for (const CapturedAttribute& a : attributes)
    if (a.name == name) return &a;
  return nullptr;
}

std::string find_chromium(const std::string& given) {
  const auto runnable = [](const fs::path& p) {
    std::error_code ec;
    return fs::is_regular_file(p, ec) && access(p.c_str(), X_OK) == 0;
  };
  if (!given.empty()) {
    if (runnable(given)) return given;
    throw EnvironmentError(fmt::format("--chromium {}: no such program (Debian's package: chromium-headless-shell)", given));
  }
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  for (const char* name : {"chromium-headless-shell", "chromium"}) {
    std::size_t start = 0;
    while (start <= dirs.size()) {
      const std::size_t end = std::min(dirs.find(':', start), dirs.size());
      const fs::path p = fs::path(dirs.substr(start, end - start)) / name;
      if (end > start && runnable(p)) return p.string();
      start = end + 1;
    }
  }
  throw EnvironmentError(
      "no headless Chromium on PATH (chromium-headless-shell or chromium): install Debian's package "
      "chromium-headless-shell (apt-get install chromium-headless-shell), or name the program with --chromium");
}

namespace {

// An integer the page's browser sent under `key`: `fallback` where the key is absent; the number
// where it is an integer T holds (an integral double too); anything else is refused (a page
// chooses these numbers, and 51e21 is no index type: converting it would be undefined)
template <typename T> T integer_of(const json& j, const char* key, T fallback) {
  const auto it = j.find(key);
  if (it == j.end()) return fallback;
  if (it->is_number_unsigned()) {
    const auto u = it->get<std::uint64_t>();
    if (std::in_range<T>(u)) return static_cast<T>(u);
  } else if (it->is_number_integer()) {
    const auto i = it->get<std::int64_t>();
    if (std::in_range<T>(i)) return static_cast<T>(i);
  } else if (it->is_number_float()) {
    const double d = it->get<double>();
    const double top = std::ldexp(1.0, std::numeric_limits<T>::digits);  // T holds [-top, top) or [0, top)
    if (d == std::floor(d) && d < top && d >= (std::numeric_limits<T>::is_signed ? -top : 0.0)) return static_cast<T>(d);
  }
  throw std::runtime_error(fmt::format("the capture report's {} is not an integer in range", key));
}


using detail::base64_decode;
using detail::base64_encode;
using detail::Chromium;
using detail::read_all;

const char* const kOrigin = "http://submission.shadecheck.invalid";

std::string content_type(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".html" || ext == ".htm") return "text/html; charset=utf-8";
  if (ext == ".js" || ext == ".mjs") return "text/javascript; charset=utf-8";
  if (ext == ".json") return "application/json";
  if (ext == ".css") return "text/css";
  if (ext == ".png") return "image/png";
  if (ext == ".jpg" || ext == ".jpeg") return "image/jpeg";
  if (ext == ".gif") return "image/gif";
  if (ext == ".svg") return "image/svg+xml";
  return "text/plain; charset=utf-8";
}

std::string percent_decode(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size() && std::isxdigit(static_cast<unsigned char>(s[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(s[i + 2]))) {
      out += static_cast<char>(std::stoi(s.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      out += s[i];
    }
  }
  return out;
}

// A file under `dir` (no link out of it, no "..", a regular file), or nothing
std::optional<fs::path> inside(const fs::path& dir, const std::string& rel) {
  if (rel.empty() || rel.find('\0') != std::string::npos) return std::nullopt;
  for (const auto& part : fs::path(rel))
    if (part == "..") return std::nullopt;
  std::error_code ec;
  const fs::path base = fs::canonical(dir, ec);
  if (ec) return std::nullopt;
  const fs::path p = fs::weakly_canonical(base / rel, ec);
  if (ec || !fs::is_regular_file(p, ec)) return std::nullopt;
  const auto [b, q] = std::mismatch(base.begin(), base.end(), p.begin(), p.end());
  if (b != base.end()) return std::nullopt;
  return p;
}

// The protocol's calls and events, and the page's requests answered from the folders served
class Session {
 public:
  Session(Chromium& b, PageCapture& cap, const fs::path& root, const BrowserOptions& opt, Clock::time_point deadline,
          std::string binding, std::string token)
      : b_(b), cap_(cap), root_(root), opt_(opt), deadline_(deadline), binding_(std::move(binding)), token_(std::move(token)) {}

  json call(const std::string& method, json params = json::object(), bool on_page = true) {
    const int id = ++next_id_;
    json msg = {{"id", id}, {"method", method}, {"params", std::move(params)}};
    if (on_page && !session_.empty()) msg["sessionId"] = session_;
    b_.send(msg);
    for (;;) {
      std::optional<json> m = b_.receive(deadline_);
      if (!m) throw Timeout{};
      if (m->contains("id") && (*m)["id"] == id) {
        if (m->contains("error"))
          throw std::runtime_error(fmt::format("{}: {}", method, (*m)["error"].value("message", std::string("failed"))));
        return m->value("result", json::object());
      }
      event(*m);
    }
  }
  // Events until the capture script reports; false at the deadline
  bool wait_for_report() {
    while (report_.empty()) {
      std::optional<json> m = b_.receive(deadline_);
      if (!m) return false;
      event(*m);
    }
    return true;
  }
  struct Timeout {};
  void set_session(std::string s) { session_ = std::move(s); }
  [[nodiscard]] const std::string& report() const { return report_; }

 private:
  std::string relative(const std::string& url) const {
    const std::string origin = std::string(kOrigin) + "/";
    if (url.rfind(origin, 0) == 0) return percent_decode(url.substr(origin.size()));
    return url;
  }
  void event(const json& m) {
    const std::string method = m.value("method", std::string());
    const json& p = m.contains("params") ? m["params"] : json::object();
    if (method == "Fetch.requestPaused") {
      serve(p);
    } else if (method == "Runtime.bindingCalled" && p.value("name", std::string()) == binding_) {
      // Only the capture script's own report counts, once
      const std::string payload = p.value("payload", std::string());
      const json r = json::parse(payload, nullptr, false);
      if (r.is_object() && r.value("token", std::string()) == token_) report_ = payload;
      else forged_ = true;
    } else if (method == "Runtime.exceptionThrown") {
      const json& d = p.contains("exceptionDetails") ? p["exceptionDetails"] : json::object();
      ConsoleLine l;
      l.level = "exception";
      l.text = d.value("text", std::string("Uncaught"));
      if (d.contains("exception") && d["exception"].is_object()) {
        const std::string desc = d["exception"].value("description", std::string());
        if (!desc.empty()) l.text = desc.substr(0, desc.find('\n'));
      }
      l.file = relative(d.value("url", std::string()));
      l.line = static_cast<int>(std::clamp<std::int64_t>(integer_of<std::int64_t>(d, "lineNumber", -1), -1, 1 << 30) + 1);
      cap_.console.push_back(l);
    } else if (method == "Runtime.consoleAPICalled") {
      ConsoleLine l;
      l.level = p.value("type", std::string("log"));
      if (p.contains("args") && p["args"].is_array())
        for (const json& a : p["args"]) {
          if (!l.text.empty()) l.text += ' ';
          if (a.contains("value")) l.text += a["value"].is_string() ? a["value"].get<std::string>() : a["value"].dump();
          else l.text += a.value("description", a.value("type", std::string()));
        }
      if (p.contains("stackTrace") && p["stackTrace"].contains("callFrames") && !p["stackTrace"]["callFrames"].empty()) {
        const json& f = p["stackTrace"]["callFrames"][0];
        l.file = relative(f.value("url", std::string()));
        l.line = static_cast<int>(std::clamp<std::int64_t>(integer_of<std::int64_t>(f, "lineNumber", -1), -1, 1 << 30) + 1);
      }
      if (cap_.console.size() < 200) cap_.console.push_back(l);
    }
  }
  void serve(const json& p) {
    const std::string rid = p.value("requestId", std::string());
    const std::string url = p.contains("request") ? p["request"].value("url", std::string()) : std::string();
    const std::string origin = std::string(kOrigin) + "/";
    std::optional<fs::path> file;
    std::string rel;
    if (url.rfind(origin, 0) == 0) {
      rel = relative(url);
      rel = rel.substr(0, rel.find_first_of("?#"));
      file = inside(root_, rel);
      if (!file && rel.rfind("lib/", 0) == 0)
        for (const std::string& lib : opt_.lib_dirs)
          if ((file = inside(lib, rel.substr(4)))) break;
    }
    if (file) {
      const std::string body = read_all(*file, 16u << 20);
      b_.send({{"id", ++next_id_},
               {"sessionId", session_},
               {"method", "Fetch.fulfillRequest"},
               {"params",
                {{"requestId", rid},
                 {"responseCode", 200},
                 {"responseHeaders", json::array({{{"name", "Content-Type"}, {"value", content_type(*file)}},
                                                  {{"name", "Cache-Control"}, {"value", "no-store"}}})},
                 {"body", base64_encode(body)}}}});
      return;
    }
    if (rel != "favicon.ico")
      cap_.blocked.push_back(url.rfind(origin, 0) == 0 ? rel + " (not in the submission's folder or the libraries supplied)"
                                                        : url + " (the browser runs offline)");
    b_.send({{"id", ++next_id_},
             {"sessionId", session_},
             {"method", "Fetch.failRequest"},
             {"params", {{"requestId", rid}, {"errorReason", "BlockedByClient"}}}});
  }

  Chromium& b_;
  PageCapture& cap_;
  fs::path root_;
  const BrowserOptions& opt_;
  Clock::time_point deadline_;
  std::string binding_, token_;
  std::string session_, report_;
  bool forged_ = false;
  int next_id_ = 0;

 public:
  [[nodiscard]] bool forged() const { return forged_; }
};

std::vector<double> numbers_of(const json& j) {
  std::vector<double> v;
  if (j.is_number()) v.push_back(j.get<double>());
  else if (j.is_boolean()) v.push_back(j.get<bool>() ? 1.0 : 0.0);
  else if (j.is_array())
    for (const json& e : j) v.push_back(e.is_number() ? e.get<double>() : e.is_boolean() && e.get<bool>() ? 1.0 : 0.0);
  return v;
}

}  // namespace

void parse_capture_report(const std::string& text, PageCapture& out) {
  const json r = json::parse(text);  // throws on bad JSON
  if (!r.is_object()) throw std::runtime_error("the capture report is not an object");
  const std::string status = r.value("status", std::string());
  out.context_type = r.value("contextType", std::string());
  out.frames = integer_of<int>(r, "frames", 0);
  if (r.contains("forced"))
    for (const json& f : r["forced"]) out.forced.push_back(f.is_string() ? f.get<std::string>() : f.dump());
  if (r.contains("unsupported"))
    for (const json& f : r["unsupported"]) out.unsupported.push_back(f.is_string() ? f.get<std::string>() : f.dump());
  out.message = r.value("message", std::string());
  out.renderer = r.value("renderer", std::string());
  if (status == "no-webgl") out.status = PageStatus::no_webgl;
  else if (status == "nothing-drawn") out.status = PageStatus::nothing_drawn;
  else if (status == "too-few-frames") out.status = PageStatus::too_few_frames;
  else if (status != "drawn") {
    out.status = PageStatus::browser_error;
    if (out.message.empty()) out.message = "the capture script reported '" + status + "'";
    return;
  }
  if (status != "drawn") return;
  out.version = r.value("version", std::string());
  const int w = integer_of<int>(r, "width", 0), h = integer_of<int>(r, "height", 0);
  if (w <= 0 || h <= 0 || w > 16384 || h > 16384) throw std::runtime_error("the canvas has no size");
  const std::vector<std::uint8_t> px = base64_decode(r.value("pixels", std::string()));
  if (px.size() != static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4)
    throw std::runtime_error("the canvas's pixels do not fill its size");
  out.canvas = Image(w, h);
  for (int y = 0; y < h; ++y)  // GL's rows bottom first; the image's top first
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 4; ++c)
        out.canvas.at(x, h - 1 - y)[c] = static_cast<float>(px[4 * (static_cast<std::size_t>(y) * w + x) + c]) / 255.0f;
  out.covered.assign(out.canvas.pixels(), 0);
  if (r.contains("coverage") && r["coverage"].is_string()) {
    const std::vector<std::uint8_t> cov = base64_decode(r["coverage"].get<std::string>());
    if (cov.size() != out.canvas.pixels()) throw std::runtime_error("the coverage does not fill the canvas");
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) out.covered[static_cast<std::size_t>(h - 1 - y) * w + x] = cov[static_cast<std::size_t>(y) * w + x];
  }
  if (r.contains("buffers") && r["buffers"].is_object())
    for (const auto& [id, data] : r["buffers"].items())
      out.buffers[std::stoi(id)] = base64_decode(data.is_string() ? data.get<std::string>() : std::string());
  if (!r.contains("draws") || !r["draws"].is_array()) throw std::runtime_error("the capture report has no draws");
  for (const json& d : r["draws"]) {
    CapturedDraw cd;
    cd.kind = d.value("kind", std::string());
    cd.mode = integer_of<unsigned>(d, "mode", 0u);
    cd.first = integer_of<std::int64_t>(d, "first", std::int64_t{0});
    cd.count = integer_of<std::int64_t>(d, "count", std::int64_t{0});
    cd.offset = integer_of<std::int64_t>(d, "offset", std::int64_t{0});
    cd.index_type = integer_of<unsigned>(d, "indexType", 0u);
    cd.no_program = d.value("noProgram", false);
    if (d.contains("shaders"))
      for (const json& s : d["shaders"])
        (integer_of<unsigned>(s, "type", 0u) == 0x8B31u ? cd.vertex_source : cd.fragment_source) = s.value("source", std::string());
    if (d.contains("uniforms"))
      for (const json& u : d["uniforms"])
        cd.uniforms.push_back({u.value("name", std::string()), integer_of<unsigned>(u, "type", 0u), numbers_of(u.value("value", json()))});
    if (d.contains("attributes"))
      for (const json& a : d["attributes"]) {
        CapturedAttribute ca;
        ca.name = a.value("name", std::string());
        ca.type = integer_of<unsigned>(a, "type", 0u);
        ca.location = integer_of<int>(a, "location", -1);
        ca.enabled = a.value("enabled", false);
        ca.buffer = integer_of<int>(a, "buffer", 0);
        ca.size = integer_of<int>(a, "size", 4);
        ca.component_type = integer_of<unsigned>(a, "componentType", 0u);
        ca.normalized = a.value("normalized", false);
        ca.stride = integer_of<int>(a, "stride", 0);
        ca.offset = integer_of<std::int64_t>(a, "offset", std::int64_t{0});
        ca.current = numbers_of(a.value("current", json()));
        cd.attributes.push_back(std::move(ca));
      }
    cd.element_buffer = integer_of<int>(d, "elementBuffer", 0);
    cd.framebuffer = d.value("framebuffer", false);
    const std::vector<double> vp = numbers_of(d.value("viewport", json()));
    for (std::size_t i = 0; i < 4 && i < vp.size(); ++i)  // (a page's numbers: NaN, or beyond an int)
      cd.viewport[i] = std::isfinite(vp[i]) ? static_cast<int>(std::clamp(vp[i], -1e9, 1e9)) : 0;
    const std::vector<double> cc = numbers_of(d.value("clearColor", json()));
    for (std::size_t i = 0; i < 4 && i < cc.size(); ++i) cd.clear_color[i] = cc[i];
    cd.depth_test = d.value("depthTest", false);
    cd.depth_func = integer_of<unsigned>(d, "depthFunc", 0u);
    cd.cull_face = d.value("cullFace", false);
    cd.cull_mode = integer_of<unsigned>(d, "cullMode", 0u);
    cd.front_face = integer_of<unsigned>(d, "frontFace", 0u);
    cd.blend = d.value("blend", false);
    cd.scissor = d.value("scissor", false);
    out.draws.push_back(std::move(cd));
  }
  out.status = PageStatus::drawn;
}

PageCapture capture_page(const std::string& page, const std::string& root, const BrowserOptions& opt) {
  const auto t0 = Clock::now();
  PageCapture cap;
  const std::string program = find_chromium(opt.chromium);
  std::error_code ec;
  const fs::path root_path = fs::canonical(root, ec);
  if (ec) throw EnvironmentError(fmt::format("{}: cannot open the folder: {}", root, ec.message()));
  const fs::path page_path = fs::weakly_canonical(page, ec);
  cap.page = fs::relative(page_path, root_path, ec).generic_string();
  if (ec || cap.page.empty() || cap.page.rfind("..", 0) == 0)
    throw EnvironmentError(fmt::format("{}: the page is not inside {}", page, root));
  const auto deadline = t0 + std::chrono::milliseconds(static_cast<long long>(opt.timeout_seconds * 1000.0));
  std::string script = browser_text::kCaptureJs;
  const auto put = [&script](const std::string& key, const std::string& value) {
    for (std::size_t at; (at = script.find(key)) != std::string::npos;) script.replace(at, key.size(), value);
  };
  // Fresh for every page: the page cannot call the binding (taken off its window before it runs)
  // nor forge a report (it cannot know the token)
  std::random_device rd;
  const std::string binding = fmt::format("__shadecheck_{:08x}{:08x}", rd(), rd());
  const std::string token = fmt::format("{:08x}{:08x}{:08x}{:08x}", rd(), rd(), rd(), rd());
  put("SHADECHECK_BINDING", binding);
  put("SHADECHECK_TOKEN", token);
  put("SHADECHECK_SETTLE_MS", std::to_string(opt.settle_ms));
  put("SHADECHECK_FRAME", std::to_string(std::max(1, opt.frame)));
  Chromium browser(program, opt);
  Session s(browser, cap, root_path, opt, deadline, binding, token);
  try {
    const json version = s.call("Browser.getVersion", json::object(), false);
    cap.browser = version.value("product", std::string());
    const json target = s.call("Target.createTarget", {{"url", "about:blank"}}, false);
    const json attached =
        s.call("Target.attachToTarget", {{"targetId", target.value("targetId", std::string())}, {"flatten", true}}, false);
    s.set_session(attached.value("sessionId", std::string()));
    s.call("Fetch.enable", {{"patterns", json::array({{{"urlPattern", "*"}}})}});
    s.call("Runtime.enable");
    s.call("Page.enable");
    s.call("Runtime.addBinding", {{"name", binding}});
    s.call("Page.addScriptToEvaluateOnNewDocument", {{"source", script}});
    std::string url = std::string(kOrigin) + "/";
    for (const char c : cap.page) {
      if (std::isalnum(static_cast<unsigned char>(c)) || std::strchr("/-_.~", c)) url += c;
      else url += fmt::format("%{:02X}", static_cast<unsigned char>(c));
    }
    const json nav = s.call("Page.navigate", {{"url", url}});
    if (nav.contains("errorText") && !nav["errorText"].get<std::string>().empty())
      throw std::runtime_error(fmt::format("the page could not be opened: {}", nav["errorText"].get<std::string>()));
    if (!s.wait_for_report()) throw Session::Timeout{};
    try {
      parse_capture_report(s.report(), cap);
    } catch (const std::exception& e) {
      cap.status = PageStatus::browser_error;
      cap.message = std::string("the capture's report could not be read: ") + e.what();
    }
  } catch (const Session::Timeout&) {
    cap.status = PageStatus::timeout;
    cap.message = fmt::format("the page did not finish frame {} within {:g} s (a loop that never ends?)", opt.frame,
                              opt.timeout_seconds);
  } catch (const std::exception& e) {
    cap.status = PageStatus::browser_error;
    cap.message = e.what();
  }
  if (s.forged()) cap.console.push_back({"error", "the page called the harness's binding with a report it did not write: ignored", "", 0});
  // A page that threw and drew nothing is said as the exception it threw
  if (cap.status == PageStatus::nothing_drawn || cap.status == PageStatus::no_webgl)
    for (const ConsoleLine& l : cap.console)
      if (l.level == "exception") {
        cap.status = PageStatus::js_exception;
        cap.message = fmt::format("{}{}: {}", l.file, l.line > 0 ? fmt::format(":{}", l.line) : std::string(), l.text);
        break;
      }
  cap.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return cap;
}

}  // namespace shadecheck
