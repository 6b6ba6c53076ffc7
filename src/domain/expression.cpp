// Implicit functions written as text, evaluated by muParser (domain layer;
// public API in tessa/shapes.hpp).
// A parsed expression is shared, immutable state plus one muParser object per
// thread that evaluates it: muParser compiles to bytecode on the first Eval()
// and evaluates on an internal stack, so a parser must never be used by two
// threads at once.
#include "tessa/shapes.hpp"

#include <muParser.h>

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <numbers>
#include <thread>
#include <unordered_map>
#include <utility>

#include "tessa/error.hpp"
#include "util/format.hpp"

namespace tessa {

namespace {

// One parser bound to its own x, y, z (muParser keeps pointers to them, so an
// Evaluator never moves: it lives behind a unique_ptr).
class Evaluator {
 public:
  explicit Evaluator(const std::string& text) {
    parser_.DefineVar("x", &x_);
    parser_.DefineVar("y", &y_);
    parser_.DefineVar("z", &z_);
    parser_.DefineConst("pi", std::numbers::pi);
    parser_.SetExpr(text);
  }
  Evaluator(const Evaluator&) = delete;
  Evaluator& operator=(const Evaluator&) = delete;

  double operator()(const Vec3& p) {
    x_ = p.x;
    y_ = p.y;
    z_ = p.z;
    return parser_.Eval();
  }
  int results() const { return parser_.GetNumResults(); }

 private:
  double x_ = 0, y_ = 0, z_ = 0;
  mu::Parser parser_;
};

// Never reused, so a per-thread cache entry can never be mistaken for that of
// a later expression allocated at the same address.
std::atomic<std::uint64_t> next_expression_id{1};

class Expression {
 public:
  Expression(std::string text, std::unique_ptr<Evaluator> first)
      : id_(next_expression_id.fetch_add(1, std::memory_order_relaxed)), text_(std::move(text)) {
    evaluators_.emplace(std::this_thread::get_id(), std::move(first));
  }

  double operator()(const Vec3& p) const {
    try {
      return local()(p);
    } catch (const mu::Parser::exception_type& e) {
      throw DomainError("expression '" + text_ + "' failed at " + util::format_point(p) + ": " +
                        e.GetMsg());
    }
  }

 private:
  // The calling thread's evaluator. Fast path: a thread-local map from
  // expression id to evaluator; on a miss, the owner's table (under the mutex)
  // finds or creates the one of this thread. The thread-local map only holds
  // borrowed pointers; entries of expressions that died are never looked up
  // again, and the map is emptied when it grows large to bound them.
  Evaluator& local() const {
    thread_local std::uint64_t last_id = 0;
    thread_local Evaluator* last = nullptr;
    thread_local std::unordered_map<std::uint64_t, Evaluator*> cache;
    if (last_id == id_) return *last;
    Evaluator* found = nullptr;
    if (const auto it = cache.find(id_); it != cache.end()) {
      found = it->second;
    } else {
      {
        const std::lock_guard<std::mutex> lock(mutex_);
        std::unique_ptr<Evaluator>& slot = evaluators_[std::this_thread::get_id()];
        // A thread id can be reused once its thread has ended; the evaluator
        // it left is then free for the new thread.
        if (!slot) slot = std::make_unique<Evaluator>(text_);
        found = slot.get();
      }
      if (cache.size() >= 1024) cache.clear();
      cache.emplace(id_, found);
    }
    last_id = id_;
    last = found;
    return *found;
  }

  std::uint64_t id_;
  std::string text_;
  mutable std::mutex mutex_;
  mutable std::unordered_map<std::thread::id, std::unique_ptr<Evaluator>> evaluators_;
};

}  // namespace

ImplicitFunction parse_expression(const std::string& text) {
  std::unique_ptr<Evaluator> first;
  try {
    first = std::make_unique<Evaluator>(text);
    (*first)(Vec3{0, 0, 0});  // muParser reports most syntax errors only here
    if (first->results() != 1) {
      throw InputError("bad expression '" + text + "': " + std::to_string(first->results()) +
                       " comma-separated values, expected one");
    }
  } catch (const mu::Parser::exception_type& e) {
    throw InputError("bad expression '" + text + "': " + e.GetMsg());
  }
  auto expression = std::make_shared<const Expression>(text, std::move(first));
  return [expression](const Vec3& p) { return (*expression)(p); };
}

}  // namespace tessa
