#include "http_table_cache.hpp"

namespace wheelset::server {

std::shared_ptr<const StudyTable> StudyTableCache::find(const std::string& job_id) {
  std::lock_guard lock(mutex_);
  const auto it = by_id_.find(job_id);
  if (it == by_id_.end()) return nullptr;
  order_.splice(order_.begin(), order_, it->second);
  return it->second->table;
}

void StudyTableCache::put(std::shared_ptr<const StudyTable> table) {
  const std::size_t bytes = table->bytes();
  if (bytes > max_bytes_) return;
  std::lock_guard lock(mutex_);
  if (const auto it = by_id_.find(table->job_id); it != by_id_.end()) {
    bytes_ -= it->second->bytes;
    order_.erase(it->second);
    by_id_.erase(it);
  }
  while (!order_.empty() && bytes_ + bytes > max_bytes_) {
    bytes_ -= order_.back().bytes;
    by_id_.erase(order_.back().table->job_id);
    order_.pop_back();
  }
  const std::string id = table->job_id;
  order_.push_front(Entry{std::move(table), bytes});
  by_id_[id] = order_.begin();
  bytes_ += bytes;
}

std::shared_ptr<const StudyTable> StudyTableCache::findOrLoad(
    const std::string& job_id, const std::function<std::shared_ptr<const StudyTable>()>& load) {
  std::promise<std::shared_ptr<const StudyTable>> loaded;
  std::unique_lock lock(mutex_);
  if (const auto it = by_id_.find(job_id); it != by_id_.end()) {
    order_.splice(order_.begin(), order_, it->second);
    return it->second->table;
  }
  if (const auto it = loading_.find(job_id); it != loading_.end()) {
    const auto pending = it->second;
    lock.unlock();  // wait for the other caller's load outside the lock
    return pending.get();
  }
  loading_.emplace(job_id, loaded.get_future().share());
  lock.unlock();
  std::shared_ptr<const StudyTable> table;
  try {
    table = load();
  } catch (...) {
    loaded.set_exception(std::current_exception());
    lock.lock();
    loading_.erase(job_id);
    throw;
  }
  put(table);
  loaded.set_value(table);
  lock.lock();
  loading_.erase(job_id);
  return table;
}

std::size_t StudyTableCache::bytes() const {
  std::lock_guard lock(mutex_);
  return bytes_;
}

std::size_t StudyTableCache::size() const {
  std::lock_guard lock(mutex_);
  return order_.size();
}

}  // namespace wheelset::server
