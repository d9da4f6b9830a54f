// The gateway's study routes (http_gateway.hpp lists them): a finished study's rows as a table
// page or an evenly spaced sample (http_study_table.hpp, cached by http_table_cache.hpp), and as
// study.csv, streamed, byte for byte the file `wheelset job get ID --out-dir D` writes (the same
// translation of the stored request, proto::fromMessage and optimiser::writeStudyCsv).
#include <limits>
#include <ostream>
#include <vector>

// The library's headers (Eigen) before httplib.h: its <resolv.h> defines a macro `_res` that
// breaks Eigen's headers included after it.
#include "design_message.hpp"
#include "translate.hpp"

#include <httplib.h>

#include "http_gateway.hpp"
#include "http_job_result.hpp"
#include "http_request.hpp"
#include "http_router.hpp"

namespace wheelset::server {

namespace {

constexpr const char* kStudyRoute = "/api/jobs/([A-Za-z0-9._-]+)";
// study.csv goes out in pieces of this size (httplib makes each write a chunk).
constexpr std::size_t kCsvChunkBytes = 64 << 10;
// A study's rows have no size limit of their own here: the store bounds the result (--max-job-result-mb).
constexpr std::int64_t kNoResultLimit = std::numeric_limits<std::int64_t>::max();

void requireStudy(const v1::Job& job) {
  if (job.kind() != v1::JOB_KIND_STUDY)
    throw HttpError(409, "FAILED_PRECONDITION",
                    "job " + job.job_id() + " is " + v1::JobKind_Name(job.kind()) +
                        ": /table, /table/sample and /study.csv are for study jobs");
}

std::vector<std::string> params(const httplib::Request& req, const char* name) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < req.get_param_value_count(name); ++i) out.push_back(req.get_param_value(name, i));
  return out;
}

// An ostream's bytes to the response in kCsvChunkBytes pieces; after a failed write (the client
// left) everything is dropped, and the stream's writer finishes at once (badbit).
class SinkBuffer : public std::streambuf {
 public:
  explicit SinkBuffer(httplib::DataSink& sink) : sink_(sink), buffer_(kCsvChunkBytes) { reset(); }
  bool failed() const { return failed_; }

 protected:
  int overflow(int c) override {
    if (!flush()) return traits_type::eof();
    if (c != traits_type::eof()) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  int sync() override { return flush() ? 0 : -1; }

 private:
  void reset() { setp(buffer_.data(), buffer_.data() + buffer_.size()); }
  bool flush() {
    const auto n = static_cast<std::size_t>(pptr() - pbase());
    if (n > 0 && !failed_) {
      failed_ = !sink_.write(pbase(), n);
      if (!failed_) noteStreamedBytes(static_cast<std::int64_t>(n));
    }
    reset();
    return !failed_;
  }

  httplib::DataSink& sink_;
  std::vector<char> buffer_;
  bool failed_ = false;
};

}  // namespace

std::shared_ptr<const StudyTable> HttpGateway::studyTableOf(const httplib::Request& req, const std::string& job_id) {
  const std::string authorization = req.get_header_value("Authorization");
  const v1::Job job = fetchJob(rpc_, authorization, job_id);  // authorisation and existence, every time
  requireStudy(job);
  return tables_->findOrLoad(job.job_id(), [&] {
    const v1::JobResult result = fetchJobResult(rpc_, authorization, job, kNoResultLimit, "");
    return std::make_shared<const StudyTable>(studyTable(job.job_id(), job.request().study(), result.study()));
  });
}

void HttpGateway::addStudyRoutes() {
  const auto query = [](const httplib::Request& req, const StudyTable& table) {
    return parseTableQuery(table, requestParam(req, "sort"), requestParam(req, "order"), params(req, "filter"),
                           requestParam(req, "failed"));
  };
  router_->add("GET", std::string(kStudyRoute) + "/table",
               [this, query](const httplib::Request& req, httplib::Response& res, const std::smatch& m) {
                 const int offset = requestInt(req, "offset", 0, 0, std::numeric_limits<int>::max());
                 const int limit = requestInt(req, "limit", kDefaultTablePageRows, 1, kMaxTablePageRows);
                 const auto table = studyTableOf(req, m[1].str());
                 const auto matched = matchedRows(*table, query(req, *table));
                 std::vector<std::size_t> page;
                 for (std::size_t p = static_cast<std::size_t>(offset);
                      p < matched.size() && page.size() < static_cast<std::size_t>(limit); ++p)
                   page.push_back(p);
                 sendJson(res, 200, tableJson(*table, matched, page, static_cast<std::size_t>(offset)).dump());
               });
  router_->add("GET", std::string(kStudyRoute) + "/table/sample",
               [this, query](const httplib::Request& req, httplib::Response& res, const std::smatch& m) {
                 const int max_rows = requestInt(req, "max_rows", kDefaultSampleRows, 1, kMaxSampleRows);
                 const auto table = studyTableOf(req, m[1].str());
                 const auto matched = matchedRows(*table, query(req, *table));
                 double stride = 1;
                 const auto sample = samplePositions(matched.size(), static_cast<std::size_t>(max_rows), &stride);
                 nlohmann::json body = tableJson(*table, matched, sample, 0);
                 body["stride"] = stride;
                 sendJson(res, 200, body.dump());
               });
  router_->add("GET", std::string(kStudyRoute) + "/study\\.csv",
               [this](const httplib::Request& req, httplib::Response& res, const std::smatch& m) {
                 const std::string authorization = req.get_header_value("Authorization");
                 const v1::Job job = fetchJob(rpc_, authorization, m[1].str());
                 requireStudy(job);
                 const auto result = std::make_shared<const v1::JobResult>(
                     fetchJobResult(rpc_, authorization, job, kNoResultLimit, ""));
                 const auto spec = std::make_shared<const optimiser::StudySpec>(toStudySpec(job.request().study()));
                 res.status = 200;
                 res.set_header("Cache-Control", "no-store");
                 res.set_header("Content-Disposition", "attachment; filename=\"" + job.job_id() + "-study.csv\"");
                 res.set_chunked_content_provider("text/csv", [result, spec](std::size_t, httplib::DataSink& sink) {
                   SinkBuffer buffer(sink);
                   std::ostream out(&buffer);
                   optimiser::writeStudyCsv(out, *spec, proto::fromMessage(result->study()));
                   out.flush();
                   if (buffer.failed()) return false;
                   sink.done();
                   return true;
                 });
               });
}

}  // namespace wheelset::server
