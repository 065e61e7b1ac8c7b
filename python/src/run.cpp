// Graph.run(): the graph runs on a thread of its own (without the GIL) while Python iterates
// over its frames. The scheduler's tap (RunOptions::on_frame) hands each completed frame's
// tapped packets to a small table here; __next__ takes them out in frame order and converts
// them (an image: a read-only numpy view of the packet's pixels). A frame may run at most
// kAhead frames ahead of the one Python waits for: the completing worker waits (holding the
// frame's credit), so a slow loop body slows the graph instead of filling memory. Leaving the
// loop early (break, an exception, KeyboardInterrupt) or close() stops the sources, lets the
// frames in flight drain (their taps dropped), closes every node (outputs renamed into place)
// and joins the thread.
#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <optional>
#include <thread>

#include "python/src/convert.hpp"
#include "python/src/module.hpp"

namespace hf::py_api {
namespace {

constexpr int64_t kAhead = 4;

struct Frame {
  Timestamp ts;
  std::vector<Packet> packets;
};

class Run {
 public:
  Run(const ValidGraph& g, RunOptions o) : taps_(o.taps) {
    o.on_frame = [this](const Timestamp& ts, std::vector<Packet>&& packets) {
      std::unique_lock lock(mu_);
      // A frame that failed is never handed over, so frames after it must not wait for it.
      while (!closing_ && ts.frame >= next_ + kAhead && ts.frame < sched_->failed_frame())
        space_.wait_for(lock, std::chrono::milliseconds(10));
      if (closing_) return;  // nobody will read it: drop it here, so the frame completes
      ready_[ts.frame] = Frame{ts, std::move(packets)};
      items_.notify_all();
    };
    sched_ = std::make_unique<Scheduler>(g, std::move(o));  // throws on an unknown tap
    thread_ = std::thread([this] { body(); });
  }
  ~Run() {
    py::gil_scoped_release nogil;  // a Python node may need the GIL to finish its frame
    stop();
  }
  Run(const Run&) = delete;
  Run& operator=(const Run&) = delete;

  py::object next() {
    std::optional<Frame> f;
    bool interrupted = false;
    {
      py::gil_scoped_release nogil;
      std::unique_lock lock(mu_);
      for (;;) {
        if (closing_) break;
        if (auto it = ready_.find(next_); it != ready_.end()) {
          f = std::move(it->second);
          ready_.erase(it);
          ++next_;
          space_.notify_all();
          break;
        }
        // Finished without frame next_: it failed; the frames after it that completed before
        // the failure was known are dropped, as sinks skip every frame from the failed one on.
        if (finished_) break;
        if (!items_.wait_for(lock, std::chrono::milliseconds(50), [&] {
              return closing_ || finished_ || ready_.count(next_);
            })) {
          lock.unlock();
          {
            py::gil_scoped_acquire gil;  // Ctrl-C reaches Python only when it runs
            interrupted = PyErr_CheckSignals() != 0;
          }
          lock.lock();
          if (interrupted) break;
        }
      }
    }
    if (interrupted) {
      close();
      throw py::error_already_set();  // KeyboardInterrupt (or what the signal handler raised)
    }
    if (!f) {
      finish();
      throw py::stop_iteration();
    }
    return to_item(*f);
  }

  // Stops the graph and waits until every node is closed; the frames not yet read are dropped.
  void close() {
    {
      py::gil_scoped_release nogil;
      stop();
    }
    ready_.clear();
  }

  // After the end (or close()): the run report, as `handflow bench` writes it.
  py::object report() const {
    if (!reported_) return py::none();
    return json_to_python(report_.to_json());
  }

 private:
  void body() {
    try {
      report_ = sched_->run();
    } catch (const std::exception& e) {
      open_error_ = e.what();  // a node could not open
    }
    close_errors_ = sched_->close();
    std::lock_guard lock(mu_);
    finished_ = true;
    items_.notify_all();
  }

  // Without the GIL.
  void stop() {
    {
      std::lock_guard lock(mu_);
      closing_ = true;
      space_.notify_all();
      items_.notify_all();
    }
    if (sched_) sched_->request_stop();
    if (thread_.joinable()) thread_.join();
    reported_ = true;
  }

  // The end of the loop: the thread is done; raises the run's error, if any.
  void finish() {
    {
      py::gil_scoped_release nogil;
      stop();
    }
    if (done_) return;
    done_ = true;
    if (!report_.error.empty()) {
      std::string msg = report_.error;
      if (!close_errors_.empty()) msg += "\n" + close_errors_;
      raise_node_error(msg, report_.error_node, report_.error_frame,
                       python_error_of(sched_->node(report_.error_node)));
    }
    if (!open_error_.empty()) {
      // "node 'x' (type) cannot open: ..."
      std::string node;
      if (open_error_.rfind("node '", 0) == 0) node = open_error_.substr(6, open_error_.find('\'', 6) - 6);
      raise_node_error(open_error_, node, -1, python_error_of(sched_->node(node)));
    }
    if (!close_errors_.empty()) raise_node_error(close_errors_, "", -1);
  }

  py::object to_item(const Frame& f) const {
    py::dict d;
    d["frame"] = f.ts.frame;
    d["t"] = f.ts.media_time_s;
    d["capture_ns"] = f.ts.capture_ns;
    d["end_of_stream"] = f.ts.end_of_stream;
    for (size_t i = 0; i < taps_.size(); ++i) d[py::str(taps_[i])] = to_python(f.packets[i]);
    return d;
  }

  const std::vector<std::string> taps_;
  std::unique_ptr<Scheduler> sched_;
  std::thread thread_;
  std::mutex mu_;
  std::condition_variable items_, space_;
  std::map<int64_t, Frame> ready_;
  int64_t next_ = 0;
  bool finished_ = false, closing_ = false, done_ = false, reported_ = false;
  RunReport report_;
  std::string open_error_, close_errors_;
};

}  // namespace

py::object start_run(const ValidGraph& g, RunOptions options) {
  return py::cast(std::make_unique<Run>(g, std::move(options)));
}

void bind_run(py::module_& m) {
  py::class_<Run>(m, "Run",
                  "The frames of a running graph (Graph.run): iterate, or use as a context "
                  "manager so the graph stops and its nodes close when the block ends.")
      .def("__iter__", [](py::object self) { return self; })
      .def("__next__", &Run::next)
      .def("close", &Run::close, "Stops the graph, closes every node and waits for it.")
      .def("__enter__", [](py::object self) { return self; })
      .def("__exit__", [](Run& r, py::args) {
        r.close();
        return false;
      })
      .def_property_readonly("report", &Run::report,
                             "The run report (as handflow.bench returns it) once the run ended.");
}

}  // namespace hf::py_api
