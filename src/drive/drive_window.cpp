#include "cdds/drive/drive_window.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <vector>

#include "cdds/core/error.hpp"

#ifdef CDDS_WITH_SDL
#include <SDL.h>
#endif

namespace cdds::drive {

namespace {

// One line of a script: at simulated time t, a key goes down or up, the stick moves, or quit.
struct ScriptEvent {
  double t = 0;
  enum Kind { kKey, kStick, kQuit } kind = kKey;
  std::string key;
  bool down = false;
  double forward = 0, left = 0;
};

std::vector<ScriptEvent> read_script(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError("--script " + path + ": cannot read");
  std::vector<ScriptEvent> events;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    line = line.substr(0, line.find('#'));
    std::istringstream s(line);
    ScriptEvent e;
    std::string what;
    if (!(s >> e.t)) {
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      throw InputError(path + ":" + std::to_string(n) + ": expected a time (s) first");
    }
    const auto fail = [&](const std::string& m) {
      throw InputError(path + ":" + std::to_string(n) + ": " + m);
    };
    if (!(e.t >= 0)) fail("the time must be >= 0");
    s >> what;
    if (what == "key") {
      std::string state;
      s >> e.key >> state;
      static const char* keys[] = {"up", "down", "left", "right", "a", "r", "space"};
      if (std::find(std::begin(keys), std::end(keys), e.key) == std::end(keys))
        fail("unknown key \"" + e.key + "\" (up, down, left, right, a, r, space)");
      if (state != "down" && state != "up") fail("expected down or up after the key");
      e.down = state == "down";
    } else if (what == "stick") {
      e.kind = ScriptEvent::kStick;
      if (!(s >> e.forward >> e.left) || std::abs(e.forward) > 1 || std::abs(e.left) > 1)
        fail("stick needs FORWARD LEFT in [-1, 1]");
    } else if (what == "quit") {
      e.kind = ScriptEvent::kQuit;
    } else {
      fail("expected key, stick or quit, got \"" + what + "\"");
    }
    std::string extra;
    if (s >> extra) fail("unexpected \"" + extra + "\"");
    if (!events.empty() && e.t < events.back().t) fail("times must not decrease");
    events.push_back(e);
  }
  return events;
}

// The keys held and how they move the stick: towards full at 2 per second while held, back
// at 4 per second when released.
struct Keys {
  bool up = false, down = false, left = false, right = false;
  void set(const std::string& k, bool d) {
    if (k == "up") up = d;
    if (k == "down") down = d;
    if (k == "left") left = d;
    if (k == "right") right = d;
  }
};

double ramp(double x, double target, double dt) {
  const double rate = std::abs(target) > std::abs(x) || target * x < 0 ? 2.0 : 4.0;
  return x < target ? std::min(target, x + rate * dt) : std::max(target, x - rate * dt);
}

}  // namespace

#ifndef CDDS_WITH_SDL

int run_drive_window(const WindowOptions&, const std::string&) {
  throw InputError("drive: this cdds was built without SDL2 (libsdl2-dev; tools/install-deps.sh)");
}

#else

namespace {

struct View {  // world metres -> window pixels, y up
  double scale = 1, ox = 0, oy = 0;
  SDL_FPoint px(double x, double y) const {
    return {static_cast<float>(ox + x * scale), static_cast<float>(oy - y * scale)};
  }
};

void fill_polygon(SDL_Renderer* r, const std::vector<SDL_FPoint>& p, SDL_Color c) {
  std::vector<SDL_Vertex> v;
  for (size_t i = 1; i + 1 < p.size(); ++i)
    for (const SDL_FPoint& q : {p[0], p[i], p[i + 1]}) v.push_back({q, c, {0, 0}});
  if (!v.empty()) SDL_RenderGeometry(r, nullptr, v.data(), static_cast<int>(v.size()), nullptr, 0);
}

void arrow(SDL_Renderer* r, const View& view, double x, double y, double heading, double v,
           double omega, SDL_Color c) {
  const double a = heading + 0.6 * omega, len = 0.25 + 1.2 * std::max(v, 0.0);
  const double ex = x + len * std::cos(a), ey = y + len * std::sin(a);
  SDL_SetRenderDrawColor(r, c.r, c.g, c.b, 255);
  for (int w = -1; w <= 1; ++w) {  // three pixels wide
    const SDL_FPoint p0 = view.px(x, y), p1 = view.px(ex, ey);
    SDL_RenderDrawLineF(r, p0.x + w, p0.y, p1.x + w, p1.y);
  }
  for (const double side : {2.6, -2.6}) {
    const SDL_FPoint p0 = view.px(ex, ey);
    const SDL_FPoint p1 = view.px(ex + 0.15 * std::cos(a + side), ey + 0.15 * std::sin(a + side));
    SDL_RenderDrawLineF(r, p0.x, p0.y, p1.x, p1.y);
  }
}

constexpr SDL_Color kChair{31, 119, 180, 255}, kBeam{255, 140, 0, 255}, kWall{90, 90, 90, 255},
    kGoal{200, 240, 200, 255}, kGuard{148, 0, 211, 255}, kUser{44, 160, 44, 255},
    kSent{200, 30, 30, 255}, kPerson{23, 190, 207, 255}, kPersonBlind{227, 119, 194, 255};

// A disc as a fan of triangles.
void fill_disc(SDL_Renderer* r, const View& view, double x, double y, double radius, SDL_Color c) {
  std::vector<SDL_FPoint> p;
  for (int k = 0; k < 16; ++k)
    p.push_back(view.px(x + radius * std::cos(k * M_PI / 8), y + radius * std::sin(k * M_PI / 8)));
  fill_polygon(r, p, c);
}

// Each person: their body (cyan if they yield to the chair, pink if they ignore it; paler
// when the LiDAR sees their legs only), an arrow along their velocity, and what the LiDAR sees of
// them outlined in black.
void draw_people(SDL_Renderer* r, const View& view, const sim::Crowd& crowd) {
  for (const sim::PersonState& p : crowd.people()) {
    if (!p.active) continue;
    SDL_Color c = p.reacts == sim::Reaction::kYield ? kPerson : kPersonBlind;
    const SDL_Color body = p.body == sim::BodyModel::kLegs
                               ? SDL_Color{static_cast<Uint8>((c.r + 510) / 3),
                                           static_cast<Uint8>((c.g + 510) / 3),
                                           static_cast<Uint8>((c.b + 510) / 3), 255}
                               : c;
    fill_disc(r, view, p.position.x, p.position.y, p.radius, body);
    arrow(r, view, p.position.x, p.position.y, p.heading,
          0.5 * std::hypot(p.velocity.x, p.velocity.y), 0, c);
  }
  std::vector<sim::Circle> seen;
  crowd.visible_circles(seen);
  SDL_SetRenderDrawColor(r, 0, 0, 0, 255);
  for (const sim::Circle& l : seen)
    for (int k = 0; k < 16; ++k) {
      const SDL_FPoint a = view.px(l.center.x + l.radius * std::cos(k * M_PI / 8),
                                   l.center.y + l.radius * std::sin(k * M_PI / 8));
      const SDL_FPoint b = view.px(l.center.x + l.radius * std::cos((k + 1) * M_PI / 8),
                                   l.center.y + l.radius * std::sin((k + 1) * M_PI / 8));
      SDL_RenderDrawLineF(r, a.x, a.y, b.x, b.y);
    }
}

void draw(SDL_Renderer* r, const View& view, const DriveSession& s) {
  SDL_SetRenderDrawColor(r, 255, 255, 255, 255);
  SDL_RenderClear(r);
  const sim::WorldSpec& w = s.scenario().world ? *s.scenario().world : s.sim().world();
  if (w.goal.kind == sim::GoalSpec::Kind::kRect) {
    fill_polygon(r, {view.px(w.goal.lo.x, w.goal.lo.y), view.px(w.goal.hi.x, w.goal.lo.y),
                     view.px(w.goal.hi.x, w.goal.hi.y), view.px(w.goal.lo.x, w.goal.hi.y)},
                 kGoal);
  }
  for (const auto& poly : s.sim().obstacle_polygons()) {
    std::vector<SDL_FPoint> p;
    for (const auto& q : poly) p.push_back(view.px(q[0], q[1]));
    fill_polygon(r, p, kWall);
  }
  const sim::Pose pose = s.sim().pose();
  const sim::LidarSpec& l = s.sim().lidar();
  const double c = std::cos(pose.theta), sn = std::sin(pose.theta);
  const double mx = pose.x + c * l.mount_x - sn * l.mount_y, my = pose.y + sn * l.mount_x + c * l.mount_y;
  SDL_SetRenderDrawColor(r, kBeam.r, kBeam.g, kBeam.b, 255);
  const std::vector<float>& scan = s.sim().scan();
  for (size_t i = 0; i < scan.size(); i += 6) {
    const double a = pose.theta + s.sim().beam_angle(static_cast<int>(i));
    const SDL_FPoint p0 = view.px(mx, my);
    const SDL_FPoint p1 = view.px(mx + scan[i] * std::cos(a), my + scan[i] * std::sin(a));
    SDL_RenderDrawLineF(r, p0.x, p0.y, p1.x, p1.y);
  }
  SDL_SetRenderDrawColor(r, kGuard.r, kGuard.g, kGuard.b, 255);
  for (const sim::Vec2& g : s.guard_points()) {
    const SDL_FPoint p = view.px(g.x, g.y);
    const SDL_FRect dot{p.x - 1.5f, p.y - 1.5f, 3, 3};
    SDL_RenderFillRectF(r, &dot);
  }
  draw_people(r, view, s.sim().crowd());
  std::vector<SDL_FPoint> fp;
  for (const sim::Vec2& q : s.sim().footprint()) fp.push_back(view.px(q.x, q.y));
  fill_polygon(r, fp, kChair);
  arrow(r, view, pose.x, pose.y, pose.theta, s.v_user(), s.omega_user(), kUser);
  arrow(r, view, pose.x, pose.y, pose.theta, s.v_sent(), s.omega_sent(), kSent);
}

void screenshot(SDL_Renderer* r, int w, int h, const std::string& path) {
  std::vector<unsigned char> rgb(static_cast<size_t>(w) * h * 3);
  if (SDL_RenderReadPixels(r, nullptr, SDL_PIXELFORMAT_RGB24, rgb.data(), 3 * w) != 0)
    throw RuntimeError(std::string("screenshot: ") + SDL_GetError());
  write_png(path, w, h, rgb.data());
}

}  // namespace

int run_drive_window(const WindowOptions& o, const std::string& command) {
  if (!(o.speed >= 0.1 && o.speed <= 64)) throw InputError("--speed: must be in [0.1, 64]");
  if (o.out.empty()) throw InputError("--out: required");
  const std::vector<ScriptEvent> script = o.script.empty() ? std::vector<ScriptEvent>{}
                                                           : read_script(o.script);
  DriveSession session(o.drive);
  if (SDL_Init(SDL_INIT_VIDEO | SDL_INIT_GAMECONTROLLER) != 0)
    throw RuntimeError(std::string("drive: no window: ") + SDL_GetError());
  SDL_Window* win = SDL_CreateWindow("cdds drive", SDL_WINDOWPOS_CENTERED, SDL_WINDOWPOS_CENTERED,
                                     o.width, o.height, 0);
  SDL_Renderer* ren = win ? SDL_CreateRenderer(win, -1, SDL_RENDERER_SOFTWARE) : nullptr;
  if (!ren) {
    const std::string e = SDL_GetError();
    SDL_Quit();
    throw RuntimeError("drive: no window: " + e);
  }
  SDL_GameController* pad = nullptr;
  for (int i = 0; i < SDL_NumJoysticks() && !pad; ++i)
    if (SDL_IsGameController(i)) pad = SDL_GameControllerOpen(i);
  const sim::WorldSpec& w = session.sim().world();
  View view;
  view.scale = std::min((o.width - 40) / w.width, (o.height - 40) / w.height);
  view.ox = (o.width - w.width * view.scale) / 2;
  view.oy = o.height - (o.height - w.height * view.scale) / 2;

  const double dt = session.sim().chair().control_period;
  const bool scripted = !script.empty();
  const bool exit_on_end = o.exit_on_end || scripted;
  Keys keys;
  StickState stick;
  double speed = o.speed, debt = 0;
  bool paused = false, quit = false, shot = false;
  size_t next_event = 0;
  Uint64 last = SDL_GetPerformanceCounter();
  const auto apply_key = [&](const std::string& k, bool down) {
    keys.set(k, down);
    if (!down) return;
    if (k == "a") session.cycle_assistance();
    if (k == "r") session.reset();
    if (k == "space") paused = !paused;
  };
  while (!quit) {
    SDL_Event e;
    while (SDL_PollEvent(&e)) {
      if (e.type == SDL_QUIT) quit = true;
      if ((e.type == SDL_KEYDOWN || e.type == SDL_KEYUP) && !e.key.repeat && !scripted) {
        const bool down = e.type == SDL_KEYDOWN;
        switch (e.key.keysym.sym) {
          case SDLK_UP: apply_key("up", down); break;
          case SDLK_DOWN: apply_key("down", down); break;
          case SDLK_LEFT: apply_key("left", down); break;
          case SDLK_RIGHT: apply_key("right", down); break;
          case SDLK_a: apply_key("a", down); break;
          case SDLK_r: apply_key("r", down); break;
          case SDLK_SPACE: apply_key("space", down); break;
          case SDLK_f: if (down) speed = std::min(16.0, speed * 2); break;
          case SDLK_s: if (down) speed = std::max(0.25, speed / 2); break;
          case SDLK_q: case SDLK_ESCAPE: quit = quit || down; break;
          default: break;
        }
      }
    }
    const Uint64 now = SDL_GetPerformanceCounter();
    debt += speed * static_cast<double>(now - last) / static_cast<double>(SDL_GetPerformanceFrequency());
    last = now;
    debt = std::min(debt, 20 * dt);
    while (!quit && !paused && debt >= dt) {
      debt -= dt;
      const double t = session.sim().time();
      for (; next_event < script.size() && script[next_event].t <= t + 1e-9; ++next_event) {
        const ScriptEvent& ev = script[next_event];
        if (ev.kind == ScriptEvent::kQuit) quit = true;
        if (ev.kind == ScriptEvent::kKey) apply_key(ev.key, ev.down);
        if (ev.kind == ScriptEvent::kStick) stick = {ev.forward, ev.left};
      }
      if (!scripted || next_event == 0 || script[next_event - 1].kind != ScriptEvent::kStick) {
        const double f = keys.up ? 1 : keys.down ? -1 : 0, l = keys.left ? 1 : keys.right ? -1 : 0;
        if (keys.up || keys.down || keys.left || keys.right || !pad) {
          stick.forward = ramp(stick.forward, f, dt);
          stick.left = ramp(stick.left, l, dt);
        }
      }
      if (pad && !scripted && !(keys.up || keys.down || keys.left || keys.right)) {
        const auto axis = [&](SDL_GameControllerAxis a) {
          const double v = -SDL_GameControllerGetAxis(pad, a) / 32767.0;
          return std::abs(v) < o.deadzone ? 0.0
                                          : std::copysign((std::abs(v) - o.deadzone) / (1 - o.deadzone), v);
        };
        stick = {axis(SDL_CONTROLLER_AXIS_LEFTY), axis(SDL_CONTROLLER_AXIS_LEFTX)};
      }
      session.step(stick);
      if (o.screenshot_at >= 0 && !shot && session.sim().time() >= o.screenshot_at - 1e-9) {
        draw(ren, view, session);
        screenshot(ren, o.width, o.height, o.screenshot);
        shot = true;
      }
      if (session.ended() && exit_on_end) quit = true;
    }
    draw(ren, view, session);
    char title[256];
    std::snprintf(title, sizeof title,
                  "cdds drive: %s | %s | v %.2f m/s (asked %.2f) | omega %.2f rad/s | %.3gx%s%s",
                  session.scenario().name.c_str(), session.assistance().c_str(), session.v_sent(),
                  session.v_user(), session.omega_sent(), speed, paused ? " | paused" : "",
                  session.ended() ? (session.record().outcome == eval::Outcome::kGoal ? " | goal"
                                                                                     : " | collision")
                                  : "");
    SDL_SetWindowTitle(win, title);
    if (quit && !o.screenshot.empty() && o.screenshot_at < 0) screenshot(ren, o.width, o.height, o.screenshot);
    SDL_RenderPresent(ren);
    if (!quit) SDL_Delay(15);
  }
  const sim::Pose p = session.sim().pose();
  const SDL_FPoint c = view.px(p.x, p.y);
  session.write(o.out, command);
  std::printf("drive: %s, %s, %.1f s, %zu periods; chair at (%.3f, %.3f) m, pixel (%d, %d); %s\n",
              session.scenario().name.c_str(), eval::outcome_name(session.record().outcome).c_str(),
              session.sim().time(), session.record().steps.size(), p.x, p.y,
              static_cast<int>(c.x), static_cast<int>(c.y), o.out.c_str());
  if (pad) SDL_GameControllerClose(pad);
  SDL_DestroyRenderer(ren);
  SDL_DestroyWindow(win);
  SDL_Quit();
  return 0;
}

#endif

}  // namespace cdds::drive
