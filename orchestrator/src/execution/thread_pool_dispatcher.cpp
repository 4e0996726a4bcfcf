#include <exception>

#include "sweep/orchestrator/execution/dispatcher.hpp"

namespace sweep::orchestrator {

ThreadPoolDispatcher::ThreadPoolDispatcher(int workers, RunExecutor& executor)
    : executor_(executor) {
  for (int i = 0; i < workers; ++i) threads_.emplace_back([this] { work(); });
}

ThreadPoolDispatcher::~ThreadPoolDispatcher() {
  {
    std::lock_guard lock(mutex_);
    closing_ = true;
  }
  work_ready_.notify_all();
  for (std::thread& t : threads_) t.join();
}

void ThreadPoolDispatcher::submit(std::size_t index, RunTask task,
                                  std::shared_ptr<RunActivity> activity, std::stop_token stop) {
  {
    std::lock_guard lock(mutex_);
    queue_.push_back(Job{index, std::move(task), std::move(activity), std::move(stop)});
  }
  work_ready_.notify_one();
}

std::vector<RunCompletion> ThreadPoolDispatcher::collect(std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  finished_ready_.wait_for(lock, timeout, [&] { return !finished_.empty(); });
  std::vector<RunCompletion> out;
  out.swap(finished_);
  return out;
}

void ThreadPoolDispatcher::work() {
  for (;;) {
    Job job;
    {
      std::unique_lock lock(mutex_);
      work_ready_.wait(lock, [&] { return closing_ || !queue_.empty(); });
      if (queue_.empty()) return;
      job = std::move(queue_.front());
      queue_.pop_front();
    }
    RunOutcome outcome;
    try {
      outcome = executor_.execute(job.task, *job.activity, job.stop);
    } catch (const std::exception& error) {  // executors should not throw; be safe anyway
      outcome.kind = RunOutcome::Kind::failed;
      outcome.error = error.what();
    } catch (...) {  // nor anything else: no exception may leave the thread (std::terminate)
      outcome.kind = RunOutcome::Kind::failed;
      outcome.error = "the run threw an exception that is no std::exception";
    }
    {
      std::lock_guard lock(mutex_);
      finished_.push_back(RunCompletion{job.index, std::move(outcome)});
    }
    finished_ready_.notify_one();
  }
}

}  // namespace sweep::orchestrator
