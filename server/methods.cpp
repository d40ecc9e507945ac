#include "methods.hpp"

#include <limits>
#include <utility>

#include "batches.hpp"
#include "grainstorm/protocol/base64.hpp"
#include "grainstorm/protocol/rpc.hpp"
#include "grainstorm/protocol/scene_json.hpp"
#include "params.hpp"
#include "rpc_errors.hpp"

namespace grainstorm::server {
namespace {

using nlohmann::json;
namespace rpc = protocol::rpc;

constexpr std::int64_t kMaxPriority = 1000000;
constexpr std::int64_t kMaxInt = std::numeric_limits<std::int64_t>::max();
// A page of job.list: about 300 KB of answer.
constexpr std::int64_t kMaxListLimit = 1000;

json optional_number(const std::optional<double>& value) {
  return value ? json(*value) : json(nullptr);
}

json store_json(const StoreHealth& health) {
  json out{{"writable", health.writable}, {"check", health.check}};
  if (!health.writable) {
    out["error"] = health.error;
    out["since"] = health.since;
  }
  return out;
}

json job_json(const JobRecord& job, const std::optional<std::string>& paused) {
  const double fraction =
      job.steps_total > 0 ? static_cast<double>(job.steps_done) / job.steps_total : 0.0;
  json out{
      {"id", job.id},
      {"name", job.name},
      {"state", to_string(job.state)},
      {"priority", job.priority},
      {"submitted_at", job.submitted_at},
      {"started_at", optional_number(job.started_at)},
      {"finished_at", optional_number(job.finished_at)},
      {"attempts", job.attempts},
      {"resumed_from_step", job.resumed_from_step ? json(*job.resumed_from_step) : json(nullptr)},
      {"progress",
       {{"step", job.steps_done},
        {"steps", job.steps_total},
        {"frames", job.frames},
        {"fraction", fraction}}}};
  if (!job.error.empty()) out["error"] = job.error;
  if (paused) out["paused"] = *paused;
  return out;
}

json job_json(const MethodContext& ctx, const JobRecord& job) {
  return job_json(job, ctx.jobs.paused(job.id));
}

// Constant time in the token's length, so a wrong guess says nothing about how close it was.
bool same_token(const std::string& given, const std::string& expected) {
  unsigned char diff = given.size() == expected.size() ? 0 : 1;
  for (std::size_t i = 0; i < given.size(); ++i) {
    diff |= static_cast<unsigned char>(given[i] ^ expected[i % expected.size()]);
  }
  return diff == 0;
}

void authorize(const MethodContext& ctx, const json& params, const char* method) {
  if (ctx.token.empty()) return;
  const auto it = params.find("token");
  if (it != params.end() && it->is_string() && same_token(it->get<std::string>(), ctx.token)) {
    return;
  }
  throw rpc::standard_error(
      rpc::code::unauthorized,
      json{{"path", "/token"},
           {"reason", std::string(method) + " needs the server's token in params.token"}});
}

json server_info(const MethodContext& ctx) {
  const Options& o = ctx.options;
  return {{"name", "grainstormd"},
          {"version", GRAINSTORM_VERSION},
          {"started_at", ctx.started_at},
          {"workers", o.workers},
          {"queued", ctx.jobs.queued()},
          {"running", ctx.jobs.running()},
          {"connections", ctx.connections()},
          {"queued_bytes", ctx.queued_bytes()},
          {"watchers", ctx.jobs.hub().watchers()},
          {"auth", !ctx.token.empty()},
          {"store", store_json(ctx.jobs.store().health())},
          {"limits",
           {{"max_connections", o.max_connections},
            {"queue", o.queue_capacity},
            {"max_line_bytes", o.session.max_line_bytes},
            {"max_batch", o.dispatch.max_batch},
            {"max_answer_bytes", o.dispatch.max_answer_bytes},
            {"stream_buffer_bytes", o.session.stream_buffer_bytes},
            {"max_watches", o.session.max_watches},
            {"request_timeout", o.session.request_timeout.count()},
            {"idle_timeout", o.session.idle_timeout.count()},
            {"write_timeout", o.session.write_timeout.count()},
            {"max_grains", o.jobs.max_grains},
            {"max_steps", o.jobs.max_steps},
            {"max_job_threads", o.jobs.max_threads},
            {"max_frame_bytes", o.jobs.max_frame_bytes},
            {"max_job_bytes", o.jobs.max_job_bytes},
            {"max_crashes", o.policy.max_crashes},
            {"keep_finished", o.policy.keep_finished},
            {"store_max_bytes", o.store.max_bytes}}}};
}

json submit(const MethodContext& ctx, const json& params) {
  authorize(ctx, params, "job.submit");
  const Params p(params, {"scene", "priority", "id"});
  const json& scene = p.object("scene");
  const auto priority = p.optional_int("priority", -kMaxPriority, kMaxPriority).value_or(0);
  auto id = p.optional_string("id");
  if (id && !valid_job_id(*id))
    throw rpc::invalid_params("/id", "expected 1 to 64 of [A-Za-z0-9._-]");
  const auto submission = ctx.jobs.submit(scene, static_cast<int>(priority), std::move(id));
  json out = job_json(ctx, submission.job);
  out["created"] = submission.created;
  return out;
}

json list(const MethodContext& ctx, const json& params) {
  const Params p(params, {"state", "limit", "before"});
  std::optional<JobState> state;
  if (const auto text = p.optional_string("state")) {
    state = parse_state(*text);
    if (!state) {
      throw rpc::invalid_params("/state",
                                "expected queued, running, succeeded, failed or cancelled");
    }
  }
  const auto limit = p.optional_int("limit", 1, kMaxListLimit).value_or(kMaxListLimit);
  const auto page = ctx.jobs.store().list(state, limit, p.optional_int("before", 1, kMaxInt));
  json jobs = json::array();
  for (const JobRecord& job : page.jobs) jobs.push_back(job_json(ctx, job));
  return {{"jobs", std::move(jobs)}, {"next", page.next ? json(*page.next) : json(nullptr)}};
}

json cancel(const MethodContext& ctx, const json& params) {
  authorize(ctx, params, "job.cancel");
  const auto cancellation = ctx.jobs.cancel(Params(params, {"id"}).string("id"));
  json out = job_json(ctx, cancellation.job);
  out["cancel_requested"] = cancellation.requested;
  return out;
}

json remove(const MethodContext& ctx, const json& params) {
  authorize(ctx, params, "job.delete");
  const std::string id = Params(params, {"id"}).string("id");
  ctx.jobs.remove(id);
  return {{"id", id}, {"deleted", true}};
}

json extend(const MethodContext& ctx, const json& params) {
  authorize(ctx, params, "job.extend");
  const Params p(params, {"id", "steps"});
  const std::string id = p.string("id");
  return job_json(ctx, ctx.jobs.extend(id, p.int_in("steps", 1, kMaxInt)));
}

json watch(const MethodContext& ctx, const json& params, Connection& caller) {
  const Params p(params, {"id", "from_seq"});
  const JobRecord job = ctx.jobs.get(p.string("id"));
  const auto from_seq = p.optional_int("from_seq", 0, kMaxInt).value_or(0);
  caller.watch(job.id, from_seq);
  return {{"id", job.id}, {"state", to_string(job.state)}, {"from_seq", from_seq}};
}

json result(const MethodContext& ctx, const json& params) {
  const JobRecord job = ctx.jobs.result(Params(params, {"id"}).string("id"));
  json out{{"id", job.id}, {"state", to_string(job.state)}};
  if (!job.error.empty()) out["error"] = job.error;
  if (!job.summary.empty()) out["summary"] = json::parse(job.summary);
  return out;
}

// A page of job.trajectory: 256 KiB of the file, 342 KiB of base64.
constexpr std::int64_t kMaxTrajectoryChunk = 256 * 1024;

json trajectory(const MethodContext& ctx, const json& params) {
  const Params p(params, {"id", "offset", "limit"});
  const std::string id = p.string("id");
  const auto offset = p.optional_int("offset", 0, kMaxInt).value_or(0);
  const auto limit = p.optional_int("limit", 1, kMaxTrajectoryChunk).value_or(kMaxTrajectoryChunk);
  const auto chunk =
      ctx.jobs.trajectory(id, static_cast<std::uint64_t>(offset), static_cast<std::size_t>(limit));
  if (!chunk) {
    throw rpc::invalid_params("/id", "job " + id +
                                         " has no trajectory on this server: its scene has no "
                                         "output.trajectory, or it has not started");
  }
  return {{"id", id},
          {"file", chunk->file},
          {"size", chunk->size},
          {"offset", offset},
          {"data", protocol::base64_encode(chunk->bytes)}};
}

json submit_batch(const MethodContext& ctx, const json& params) {
  authorize(ctx, params, "batch.submit");
  const Params p(params, {"scene", "grid", "priority", "id"});
  const auto priority = p.optional_int("priority", -kMaxPriority, kMaxPriority).value_or(0);
  auto id = p.optional_string("id");
  if (id && !valid_job_id(*id))
    throw rpc::invalid_params("/id", "expected 1 to 40 of [A-Za-z0-9._-]");
  return server::submit_batch(ctx.jobs, p.object("scene"), p.object("grid"),
                              static_cast<int>(priority), std::move(id));
}

// A page of batch.runs: about 1.5 KB a run.
constexpr std::int64_t kMaxRunsPage = 500;

json runs(const MethodContext& ctx, const json& params) {
  const Params p(params, {"id", "from", "limit"});
  return batch_runs(ctx.jobs, p.string("id"), p.optional_int("from", 0, kMaxInt).value_or(0),
                    p.optional_int("limit", 1, kMaxRunsPage).value_or(kMaxRunsPage));
}

// The job layer's errors become JSON-RPC errors here, for every method alike.
Method mapping_job_errors(Method method) {
  return [method = std::move(method)](const json& params, Connection& caller) {
    try {
      return method(params, caller);
    } catch (const JobError& e) {
      throw rpc_error(e);
    }
  };
}

}  // namespace

void add_methods(Dispatcher& dispatcher, const MethodContext& ctx) {
  using W = Dispatcher::Writes;
  const auto add = [&dispatcher](std::string name, Method method, W writes = W::no) {
    dispatcher.add(std::move(name), mapping_job_errors(std::move(method)), writes);
  };
  // Methods keep a pointer to the context, which main() keeps alive while the server runs.
  const MethodContext* c = &ctx;
  add("server.info", [c](const json& params, Connection&) {
    Params(params, {});
    return server_info(*c);
  });
  add("scene.validate", [c](const json& params, Connection&) {
    return json{
        {"scene", protocol::describe(c->jobs.validate(Params(params, {"scene"}).object("scene")))}};
  });
  add(
      "job.submit", [c](const json& params, Connection&) { return submit(*c, params); }, W::yes);
  add("job.status", [c](const json& params, Connection&) {
    return job_json(*c, c->jobs.get(Params(params, {"id"}).string("id")));
  });
  add("job.list", [c](const json& params, Connection&) { return list(*c, params); });
  add(
      "job.cancel", [c](const json& params, Connection&) { return cancel(*c, params); }, W::yes);
  add(
      "job.delete", [c](const json& params, Connection&) { return remove(*c, params); }, W::yes);
  add(
      "job.extend", [c](const json& params, Connection&) { return extend(*c, params); }, W::yes);
  add("job.watch",
      [c](const json& params, Connection& caller) { return watch(*c, params, caller); });
  add("job.result", [c](const json& params, Connection&) { return result(*c, params); });
  add("job.trajectory", [c](const json& params, Connection&) { return trajectory(*c, params); });
  add(
      "batch.submit", [c](const json& params, Connection&) { return submit_batch(*c, params); },
      W::yes);
  add("batch.status", [c](const json& params, Connection&) {
    return batch_status(c->jobs, Params(params, {"id"}).string("id"));
  });
  add("batch.result", [c](const json& params, Connection&) {
    return batch_result(c->jobs, Params(params, {"id"}).string("id"));
  });
  add("batch.runs", [c](const json& params, Connection&) { return runs(*c, params); });
  add(
      "batch.cancel",
      [c](const json& params, Connection&) {
        authorize(*c, params, "batch.cancel");
        return cancel_batch(c->jobs, Params(params, {"id"}).string("id"));
      },
      W::yes);
}

}  // namespace grainstorm::server
