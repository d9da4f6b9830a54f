#pragma once
// Parsed study tables kept between requests (http_study_routes.cpp): a finished job's result
// never changes, and parsing a 100 000-row result takes longer than a page of it. Least recently
// used first out, bounded by the tables' bytes. Every request still makes its GetJob call first
// (authorisation and existence) before it uses the cache. Thread-safe.

#include <cstddef>
#include <functional>
#include <future>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>

#include "http_study_table.hpp"

namespace wheelset::server {

/// The cache's bound: a few large studies (a 100 000-row study of 20 columns is about 20 MB)
/// beside the server's own memory.
inline constexpr std::size_t kStudyTableCacheBytes = std::size_t{256} << 20;

class StudyTableCache {
 public:
  explicit StudyTableCache(std::size_t max_bytes = kStudyTableCacheBytes) : max_bytes_(max_bytes) {}

  /// The table of `job_id`, or nullptr; a hit becomes the most recently used.
  std::shared_ptr<const StudyTable> find(const std::string& job_id);
  /// Keeps `table` (a table larger than the bound is not kept), evicting the least recently used.
  void put(std::shared_ptr<const StudyTable> table);
  /// The table of `job_id`: from the cache, else from `load` (then kept). Concurrent callers for
  /// the same job wait for one load (a study page asks for its table and its sample at once: two
  /// parses of a 77 MB result otherwise); a load's exception reaches each of them, and the next
  /// call loads again.
  std::shared_ptr<const StudyTable> findOrLoad(const std::string& job_id,
                                               const std::function<std::shared_ptr<const StudyTable>()>& load);
  std::size_t bytes() const;
  std::size_t size() const;

 private:
  struct Entry {
    std::shared_ptr<const StudyTable> table;
    std::size_t bytes;
  };
  using Order = std::list<Entry>;  // most recently used first
  const std::size_t max_bytes_;
  mutable std::mutex mutex_;
  Order order_;
  std::unordered_map<std::string, Order::iterator> by_id_;
  std::unordered_map<std::string, std::shared_future<std::shared_ptr<const StudyTable>>> loading_;
  std::size_t bytes_ = 0;
};

}  // namespace wheelset::server
