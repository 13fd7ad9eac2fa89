#include "fzm/navigator/planned_escape.hpp"

#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <numbers>
#include <thread>
#include <utility>

#include "fzm/navigator/conventions.hpp"

namespace fzm::navigator {

namespace {

constexpr double kStopMarginM = 0.05;       // the braking cap stops this short of what is ahead
constexpr double kBodyMarginM = 0.01;       // ... for the footprint grown by this
constexpr std::size_t kNearestSearch = 40;  // path cells searched ahead for the one nearest the robot
constexpr double kBubbleM = 0.04;           // readings ahead are kept this far off ...
constexpr double kBrakeMps2 = 0.4;          // ... braking at this rate
constexpr double kBlockedAheadM = 1.5;  // a newly blocked cell this far along the path forces a new search

}  // namespace

OccupancyParams occupancy_params(const NavigatorParams& params) {
  const PlanParams& q = params.escape.plan;
  OccupancyParams m;
  m.join_m = 2.0 * params.footprint_radius_m;
  m.resolution_m = q.resolution_m;
  m.window_m = q.window_m;
  m.max_range_m = q.max_range_m;
  // The search reads clearances only against inscribed + inflation (its
  // costs), inscribed + leave_clearance_m (leaving) and inscribed + half a
  // cell (the start's floor); beyond the largest of them, plus a cell's
  // diagonal (clearances are measured to the recorded return, cells are
  // found by their centres) and a cell to spare, they need not be known.
  const PlanCosts k = plan_costs(params);
  m.max_clearance_m = k.inscribed_m + std::max({k.inflation_m, q.leave_clearance_m, 0.5 * q.resolution_m}) +
                      (std::numbers::sqrt2 / 2.0 + 1.0) * q.resolution_m;
  return m;
}

PlanCosts plan_costs(const NavigatorParams& params) {
  const PlanParams& q = params.escape.plan;
  PlanCosts k;
  k.inscribed_m = params.footprint_radius_m + q.inscribed_margin_m;
  k.inflation_m = q.inflation_m;
  k.cost_weight = q.cost_weight;
  return k;
}

namespace {

// A mover's trail: the cells within `radius_m` of the segment it covered over
// the last `trail_s` (at its estimated velocity) and farther than that from
// where it is now. The track point is the centroid of its returns (its near
// surface), so the radius covers the body behind it.
void clear_trails(OccupancyMemory& memory, std::span<const Trail> trails, double radius_m,
                  double trail_s) noexcept {
  const double r = radius_m, r2 = r * r;
  for (const Trail& t : trails) {
    const Eigen::Vector2d b = t.position, a = b - t.velocity * trail_s;
    const Eigen::Vector2d ab = b - a;
    const double len2 = ab.squaredNorm();
    const Cell lo = memory.cell_of(std::min(a.x(), b.x()) - r, std::min(a.y(), b.y()) - r);
    const Cell hi = memory.cell_of(std::max(a.x(), b.x()) + r, std::max(a.y(), b.y()) + r);
    for (int j = std::max(lo.j, 0); j <= std::min(hi.j, memory.size() - 1); ++j) {
      for (int i = std::max(lo.i, 0); i <= std::min(hi.i, memory.size() - 1); ++i) {
        const Eigen::Vector2d c(memory.x_of(i), memory.y_of(j));
        if ((c - b).squaredNorm() <= r2) continue;  // where it is now: still occupied
        const double u = len2 > 0.0 ? std::clamp((c - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
        if ((c - (a + u * ab)).squaredNorm() <= r2) memory.forget({i, j});
      }
    }
  }
}

struct SearchRequest {
  std::uint64_t id = 0;
  double x_m = 0.0, y_m = 0.0, goal_x_m = 0.0, goal_y_m = 0.0;
  bool realtime = false;  // Perception::realtime of the step that asked
};

// The search itself, wherever it runs, into `out`; with `keep_clearances`
// (a worker's search, whose map goes on changing) a copy of the clearances
// it was planned on.
void run_search(OccupancyMemory& map, GridPlanner& planner, const PlanCosts& costs, const SearchRequest& q,
                EscapeSearch& out, bool keep_clearances) noexcept {
  map.update_clearance();
  out.id = q.id;
  out.result = planner.plan(map, costs, q.x_m, q.y_m, q.goal_x_m, q.goal_y_m);
  out.path.clear();
  for (const Cell& c : planner.path()) out.path.push_back(map.world(c));
  out.moves = map.moves();
  if (keep_clearances) std::ranges::copy(map.clearances(), out.clearance.begin());
}

void size_search(EscapeSearch& s, int cells, bool keep_clearances) {
  const auto total = static_cast<std::size_t>(cells) * static_cast<std::size_t>(cells);
  s.path.reserve(total);
  if (keep_clearances) s.clearance.assign(total, OccupancyMemory::kFar);
}

}  // namespace

// The worker's queue holds what the step did to its map (a scan with the
// trails it cleared) and the searches it asked for, in order; the worker
// replays them on its own map, so its map at a search is the step's map when
// the search was asked — whatever the worker's timing — and a search's
// result is the one the step would have computed itself. One search at a
// time: the escape asks for the next only once it has taken the last up.
//
// No lock is shared with the step: a single-producer, single-consumer ring
// and C++20 atomic waits. A mutex would let the worker, which runs at the
// lowest priority under a live clock, hold up the step whenever it was
// preempted inside a critical section (priority inversion).
class EscapeSearchWorker {
 public:
  EscapeSearchWorker(const OccupancyParams& map, const PlanCosts& costs, double ring_radius_m,
                     double clear_radius_m, double clear_trail_s)
      : costs_(costs),
        ring_radius_m_(ring_radius_m),
        clear_radius_m_(clear_radius_m),
        clear_trail_s_(clear_trail_s),
        map_(map),
        planner_(map_.size()),
        queue_(kQueue) {
    for (Op& op : queue_) {
      op.ranges.reserve(64);
      op.trails.reserve(16);
    }
    size_search(result_, map_.size(), true);
    thread_ = std::thread([this] { run(); });
  }

  ~EscapeSearchWorker() {
    stop_.store(true, std::memory_order_release);
    wake();
    thread_.join();
  }

  EscapeSearchWorker(const EscapeSearchWorker&) = delete;
  EscapeSearchWorker& operator=(const EscapeSearchWorker&) = delete;

  void push_scan(const Perception& p, std::span<const Trail> trails) noexcept {
    Op& op = slot();
    op.search = false;
    op.x_m = p.x_m;
    op.y_m = p.y_m;
    op.heading_rad = p.heading_rad;
    op.scan = *p.scan;
    op.ranges.assign(p.scan->ranges_m.begin(), p.scan->ranges_m.end());
    op.trails.assign(trails.begin(), trails.end());
    // Scans alone are replayed in bursts, not one wake-up per step: the
    // worker is woken for a search, or once kBurst scans wait.
    if (publish() - applied_.load(std::memory_order_acquire) >= kBurst) wake();
  }

  void push_search(const SearchRequest& q) noexcept {
    Op& op = slot();
    op.search = true;
    op.request = q;
    publish();
    wake();
  }

  // Search `id` into `into` (the buffers exchanged) once it is done: false
  // when it is not yet and `wait` is false.
  bool take(std::uint64_t id, EscapeSearch& into, bool wait) noexcept {
    std::uint64_t done = done_.load(std::memory_order_acquire);
    while (done != id) {
      if (!wait) return false;
      done_.wait(done, std::memory_order_acquire);
      done = done_.load(std::memory_order_acquire);
    }
    std::swap(result_, into);  // the worker writes result_ again only for the next search
    return true;
  }

 private:
  struct Op {
    bool search = false;
    double x_m = 0.0, y_m = 0.0, heading_rad = 0.0;
    ScanView scan;  // geometry only: its ranges are `ranges`
    std::vector<float> ranges;
    std::vector<Trail> trails;
    SearchRequest request;
  };
  // Steps the worker may fall behind before a step waits for room (a
  // search is well under a millisecond, a step 50 ms of a live clock): 51 s
  // at 20 Hz, so that only a machine saturated that long by busier threads
  // than an idle-priority one makes a step wait for it (measured: with a
  // ring of 64 and both cores busy, the loop's p99 went to 40 ms).
  static constexpr std::size_t kQueue = 1024;
  static constexpr std::size_t kBurst = 32;

  // The next free slot (waits while the ring is full).
  Op& slot() noexcept {
    const std::size_t w = written_.load(std::memory_order_relaxed);
    std::size_t a = applied_.load(std::memory_order_acquire);
    while (w - a >= kQueue) {
      // Dekker-style with the worker's store of applied_ and load of
      // room_wanted_ (both seq_cst): one of the two sees the other.
      room_wanted_.store(true);
      a = applied_.load();
      if (w - a < kQueue) break;
      wake();
      applied_.wait(a);
      a = applied_.load();
    }
    room_wanted_.store(false, std::memory_order_relaxed);
    return queue_[w % kQueue];
  }
  // Hands the slot over; returns the count of ops written.
  std::size_t publish() noexcept {
    const std::size_t w = written_.load(std::memory_order_relaxed) + 1;
    written_.store(w, std::memory_order_release);
    return w;
  }
  void wake() noexcept {
    wakes_.fetch_add(1, std::memory_order_release);
    wakes_.notify_one();
  }

  void run() noexcept {
    std::size_t a = 0;
    while (true) {
      // Read the wake count before looking for work, so that a wake-up
      // between the look and the wait is not lost.
      const std::uint32_t seen = wakes_.load(std::memory_order_acquire);
      const std::size_t w = written_.load(std::memory_order_acquire);
      if (a == w) {
        if (stop_.load(std::memory_order_acquire)) return;
        wakes_.wait(seen, std::memory_order_acquire);
        continue;
      }
      for (; a != w; ++a) {
        Op& op = queue_[a % kQueue];
        if (op.search) {
          if (op.request.realtime && !yielding_cpu_) yield_cpu();
          run_search(map_, planner_, costs_, op.request, result_, true);
          done_.store(op.request.id, std::memory_order_release);
          done_.notify_one();
        } else {
          ScanView scan = op.scan;
          scan.ranges_m = op.ranges;
          map_.follow(op.x_m, op.y_m);
          map_.insert(scan, op.x_m, op.y_m, op.heading_rad, ring_radius_m_);
          if (!op.trails.empty()) clear_trails(map_, op.trails, clear_radius_m_, clear_trail_s_);
        }
        applied_.store(a + 1);
        if (room_wanted_.load()) applied_.notify_one();  // no wake-up call per op when nobody waits
      }
    }
  }

  // Under a live clock the control loop comes first: the worker drops to
  // SCHED_IDLE, which any other thread preempts the moment it wakes (a nice
  // value only weighs its share: measured, nice 19 left the loop's p99 at
  // the in-step search's). Once: an unprivileged thread cannot leave
  // SCHED_IDLE, and a navigator's clock does not change kind. Under a
  // lockstep clock it keeps the process's policy, since a step waits for it.
  // (Lowering one's own policy is always allowed; were it not, the search
  // would only compete harder.)
  void yield_cpu() noexcept {
    yielding_cpu_ = true;
    const sched_param none{};
    (void)pthread_setschedparam(pthread_self(), SCHED_IDLE, &none);
  }

  const PlanCosts costs_;
  const double ring_radius_m_, clear_radius_m_, clear_trail_s_;
  bool yielding_cpu_ = false;  // worker thread only
  OccupancyMemory map_;
  GridPlanner planner_;
  EscapeSearch result_;  // written by the worker until done_ names it, then the step's

  std::vector<Op> queue_;
  std::atomic<std::size_t> written_{0}, applied_{0};  // ops handed over, ops replayed
  std::atomic<std::uint64_t> done_{0};                // id of the last search finished
  std::atomic<std::uint32_t> wakes_{0};
  std::atomic<bool> stop_{false};
  std::atomic<bool> room_wanted_{false};  // the step waits for room in the queue
  std::thread thread_;
};

PlannedEscape::PlannedEscape(const BehaviorContext& c)
    : params_(c.params.escape),
      clear_radius_m_(c.params.tracking.enabled ? c.params.tracking.clear_radius_m : 0.0),
      clear_trail_s_(c.params.tracking.enabled ? c.params.tracking.clear_trail_s : 0.0),
      footprint_m_(c.params.footprint_radius_m),
      costs_(plan_costs(c.params)),
      memory_(occupancy_params(c.params)),
      planner_(params_.plan.background ? 1 : memory_.size()) {
  trails_.reserve(16);
  size_search(search_, memory_.size(), params_.plan.background);
  if (params_.plan.background) {
    worker_ = std::make_unique<EscapeSearchWorker>(occupancy_params(c.params), costs_, footprint_m_,
                                                   clear_radius_m_, clear_trail_s_);
  }
}

PlannedEscape::~PlannedEscape() = default;

void PlannedEscape::observe(const Perception& p) noexcept {
  take_up(p);
  if (p.scan == nullptr) return;
  memory_.follow(p.x_m, p.y_m);
  memory_.insert(*p.scan, p.x_m, p.y_m, p.heading_rad, footprint_m_);
  trails_.clear();
  if (clear_radius_m_ > 0.0 && clear_trail_s_ > 0.0) {
    for (const Track& t : p.tracks) {
      if (t.confirmed && t.moving) trails_.push_back({t.position, t.velocity});
    }
    clear_trails(memory_, trails_, clear_radius_m_, clear_trail_s_);
  }
  if (worker_) worker_->push_scan(p, trails_);
}

void PlannedEscape::activate(const Perception& p) noexcept {
  hit_distance_ = p.goal_distance_m;
  turn_sign_ = 0;
  stall_x_ = p.x_m;
  stall_y_ = p.y_m;
  stall_t_ = p.time_s;
  activation_floor_ = next_id_ + 1;
  blocked_at_id_ = 0;
  ask(p);
}

void PlannedEscape::ask(const Perception& p) noexcept {
  if (pending_id_ != 0) {
    ask_again_ = true;
    return;
  }
  ask_again_ = false;
  asked_at_s_ = p.time_s;
  asked_moves_ = memory_.moves();
  const SearchRequest q{++next_id_, p.x_m, p.y_m, p.goal_x_m, p.goal_y_m, p.realtime};
  if (worker_) {
    worker_->push_search(q);
    pending_id_ = q.id;
    return;
  }
  run_search(memory_, planner_, costs_, q, search_, false);
  ++plans_;
  along_ = 0;
}

void PlannedEscape::take_up(const Perception& p) noexcept {
  if (pending_id_ == 0 || !worker_->take(pending_id_, search_, !p.realtime)) return;
  pending_id_ = 0;
  ++plans_;
  along_ = 0;
}

float PlannedEscape::clearance(Cell c) const noexcept {
  if (search_.id == 0 || search_.moves != memory_.moves() || !memory_.inside(c)) return OccupancyMemory::kFar;
  if (!worker_) return memory_.clearance(c);  // no update_clearance() since the search
  return search_.clearance[static_cast<std::size_t>(c.j) * static_cast<std::size_t>(memory_.size()) +
                           static_cast<std::size_t>(c.i)];
}

// A cell the last scan found occupied lies within the inscribed radius of
// the way ahead (the clearances the path was planned on are older).
bool PlannedEscape::path_blocked(std::size_t from) const noexcept {
  if (memory_.newly_occupied_overflow()) return true;
  const auto fresh = memory_.newly_occupied();
  if (fresh.empty()) return false;
  const auto& path = search_.path;
  const auto cells = static_cast<std::size_t>(kBlockedAheadM / memory_.resolution_m());
  const double r = costs_.inscribed_m / memory_.resolution_m();
  const double r2 = r * r;
  for (std::size_t k = from; k < path.size() && k < from + cells; ++k) {
    for (const Cell& c : fresh) {
      const WorldCell w = memory_.world(c);
      const auto di = static_cast<double>(w.i - path[k].i), dj = static_cast<double>(w.j - path[k].j);
      if (di * di + dj * dj < r2) return true;
    }
  }
  return false;
}

Motion PlannedEscape::compute(const Perception& p) noexcept {
  if (p.scan == nullptr) return {};
  if (std::hypot(p.x_m - stall_x_, p.y_m - stall_y_) >= params_.stall_distance_m) {
    stall_x_ = p.x_m;
    stall_y_ = p.y_m;
    stall_t_ = p.time_s;
  }
  if (current() && path_blocked(along_)) {
    blocked_at_id_ = next_id_ + 1;  // the next search asked (this one, or the next if one is under way)
    ask(p);
  } else if (ask_again_ || (current() && (p.time_s - asked_at_s_ >= params_.plan.replan_s ||
                                          memory_.moves() != asked_moves_))) {
    ask(p);
  }
  Motion m;
  if (!current() || search_.id < blocked_at_id_) {
    // The escape's first search, or one round what the ring has just found
    // on the way, is under way (the next step takes it up): stop rather
    // than drive on blind or into it.
    m.delta_speed_mps = -p.speed_mps;
    return m;
  }
  const auto& path = search_.path;
  if (search_.result == PlanResult::kNone || path.empty()) {
    // Nowhere to go on the map: stand and look round (the ring sees more
    // as it turns; failed() hands back after stall_s).
    m.delta_heading_rad = std::numbers::pi / 8.0;
    m.delta_speed_mps = -p.speed_mps;
    return m;
  }
  // The path cell nearest the robot, a little way ahead of the last one.
  double best = std::numeric_limits<double>::infinity();
  const std::size_t from = along_;
  for (std::size_t k = from; k < path.size() && k < from + kNearestSearch; ++k) {
    const double d = std::hypot(memory_.x_of(path[k]) - p.x_m, memory_.y_of(path[k]) - p.y_m);
    if (d < best) {
      best = d;
      along_ = k;
    }
  }
  // The look-ahead point: the first cell carrot_m from the robot, else the
  // path's end (or the goal itself, when the path reaches it).
  double cx = memory_.x_of(path.back()), cy = memory_.y_of(path.back());
  if (search_.result == PlanResult::kReached) {
    cx = p.goal_x_m;
    cy = p.goal_y_m;
  }
  for (std::size_t k = along_; k < path.size(); ++k) {
    const double x = memory_.x_of(path[k]), y = memory_.y_of(path[k]);
    if (std::hypot(x - p.x_m, y - p.y_m) >= params_.plan.carrot_m) {
      cx = x;
      cy = y;
      break;
    }
  }
  const double dir = geometry::wrap_angle(std::atan2(cy - p.y_m, cx - p.x_m) - p.heading_rad);
  const double v_max = std::min(params_.speed_mps, p.max_speed_mps);
  const FreeRunGeometry body{footprint_m_, footprint_m_ + kBodyMarginM, 2.0 * footprint_m_};
  m = drive_towards(dir, v_max, p, body, kStopMarginM, turn_sign_);
  // A bubble round the body: no reading in the forward half may be
  // approached faster than the robot could stop short of kBubbleM from it
  // (a reading at bearing g closes at v cos g). Below the ring's range_min a
  // reading says nothing more, and a corner between two beams is not seen at
  // all, so the robot keeps off rather than relying on the last centimetres.
  const std::size_t n = p.scan->ranges_m.size();
  double v_cap = std::numeric_limits<double>::infinity();
  for (std::size_t b = 0; b < n; ++b) {
    const double r = usable_range(p.scan->ranges_m[b], p.scan->range_min_m);
    if (!(r < 1.0)) continue;
    const double c = std::cos(p.scan->beam_angle_rad(b));
    if (c <= 0.0) continue;
    v_cap = std::min(v_cap, std::sqrt(2.0 * kBrakeMps2 * std::max(0.0, r - kBubbleM)) / c);
  }
  const double v = std::min(p.speed_mps + m.delta_speed_mps, v_cap);
  m.delta_speed_mps = v - p.speed_mps;
  return m;
}

bool PlannedEscape::line_clear(double x, double y, double gx, double gy, double clearance_m) const noexcept {
  const double length = std::hypot(gx - x, gy - y);
  const double step = 0.5 * memory_.resolution_m();
  const auto steps = static_cast<std::size_t>(std::ceil(length / step));
  for (std::size_t k = 0; k <= steps; ++k) {
    const double t = steps == 0 ? 1.0 : static_cast<double>(k) / static_cast<double>(steps);
    const Cell c = memory_.cell_of(x + t * (gx - x), y + t * (gy - y));
    if (!memory_.inside(c)) return true;  // beyond what the map knows
    if (memory_.occupied(c) || static_cast<double>(clearance(c)) < clearance_m) return false;
  }
  return true;
}

bool PlannedEscape::done(const Perception& p) const noexcept {
  if (!(p.goal_distance_m < hit_distance_ - params_.leave_margin_m)) return false;
  // The clearances are those of the search in use; a window that has moved
  // since holds none (a search is asked again).
  if (!current() || memory_.moves() != search_.moves) return false;
  return line_clear(p.x_m, p.y_m, p.goal_x_m, p.goal_y_m,
                    costs_.inscribed_m + params_.plan.leave_clearance_m);
}

bool PlannedEscape::failed(const Perception& p) const noexcept {
  if (params_.stall_s > 0.0 && p.time_s - stall_t_ >= params_.stall_s) return true;
  if (current() && search_.result == PlanResult::kClosest && !search_.path.empty()) {
    const WorldCell end = search_.path.back();
    return std::hypot(memory_.x_of(end) - p.x_m, memory_.y_of(end) - p.y_m) < 2.0 * memory_.resolution_m();
  }
  return false;
}

}  // namespace fzm::navigator
