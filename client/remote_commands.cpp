// grainstorm submit | watch | info | status | list | cancel | delete | result, against --server
// HOST:PORT (or $GRAINSTORM_SERVER). Exit status: 0 ok (for submit --watch and watch: the job
// succeeded), 2 usage or invalid scene, 1 anything else.
#include "remote_commands.hpp"

#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "file_io.hpp"
#include "grainstorm/protocol/base64.hpp"
#include "grainstorm/protocol/json_text.hpp"
#include "grainstorm/protocol/rpc.hpp"
#include "job_stream.hpp"
#include "rpc_client.hpp"

namespace grainstorm::client {

namespace {

using nlohmann::json;
namespace rpc = protocol::rpc;

struct RemoteOptions {
  std::string server;
  std::string token_file;
  bool json = false;
  std::string id;
  std::string scene_file;
  bool watch = false;
  int priority = 0;
  std::string job_id;  // submit --id
  std::int64_t from_seq = 0;
  std::string state;
  std::string out_file;  // trajectory --out
};

json with_token(json params, const RemoteOptions& o) {
  return client::with_token(std::move(params), o.token_file);
}

void report(const rpc::Error& e) {
  report_server_error(e);
}

}  // namespace

json with_token(json params, const std::string& token_file) {
  std::string t = token_file.empty() ? "" : read_file(token_file);
  if (t.empty()) {
    if (const char* env = std::getenv("GRAINSTORM_TOKEN")) t = env;
  }
  while (!t.empty() && (t.back() == '\n' || t.back() == '\r' || t.back() == ' ')) t.pop_back();
  if (!t.empty()) params["token"] = std::move(t);
  return params;
}

void report_server_error(const rpc::Error& e) {
  std::cerr << "error: " << e.what();
  if (e.data().is_object()) {
    if (e.data().contains("path")) std::cerr << ": " << e.data().at("path").get<std::string>();
    if (e.data().contains("reason")) std::cerr << ": " << e.data().at("reason").get<std::string>();
  }
  std::cerr << '\n';
  exit_with(e.code() == rpc::code::invalid_params ? kExitUsage : kExitFailure);
}

namespace {

// A Unix time as local date and time; "-" for none (a job not started yet).
std::string clock_time(const json& unix_seconds) {
  if (!unix_seconds.is_number()) return "-";
  const auto t = static_cast<std::time_t>(unix_seconds.get<double>());
  std::tm local{};
  localtime_r(&t, &local);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%d %H:%M:%S", &local);
  return text;
}

// One line a job; an attempt that went on from a checkpoint says from which step.
void print_job(const json& job) {
  const json& p = job.at("progress");
  const json& from = job.value("resumed_from_step", json(nullptr));
  const std::string resumed =
      from.is_number_integer() ? " (from step " + std::to_string(from.get<long long>()) + ")" : "";
  std::printf("%-20s %-10s %5.1f%%  step %lld/%lld  attempts %d%s  submitted %s  started %s  %s\n",
              job.at("id").get<std::string>().c_str(), job.at("state").get<std::string>().c_str(),
              100.0 * p.at("fraction").get<double>(), p.at("step").get<long long>(),
              p.at("steps").get<long long>(), job.at("attempts").get<int>(), resumed.c_str(),
              clock_time(job.at("submitted_at")).c_str(), clock_time(job.at("started_at")).c_str(),
              job.at("name").get<std::string>().c_str());
}

void print(const RemoteOptions& o, const json& job) {
  if (o.json) {
    std::cout << job.dump() << '\n';
  } else {
    print_job(job);
  }
}

int outcome(const std::string& state) {
  return state == "succeeded" ? 0 : kExitFailure;
}

void submit(const RemoteOptions& o) {
  json scene;
  try {
    scene = protocol::parse_json_text(read_file(o.scene_file));
  } catch (const protocol::JsonTextError& e) {
    std::cerr << "error: " << o.scene_file << ": " << e.what() << '\n';
    exit_with(kExitUsage);
  }
  RpcClient client(server_address(o.server));
  json params{{"scene", scene}, {"priority", o.priority}};
  if (!o.job_id.empty()) params["id"] = o.job_id;
  const json job = client.call("job.submit", with_token(params, o));
  if (o.json) {
    std::cout << job.dump() << '\n' << std::flush;
  } else {
    std::cout << job.at("id").get<std::string>() << '\n' << std::flush;
  }
  if (!o.watch) return;
  if (const int code = outcome(follow_job(client, job.at("id"), 0, o.json))) exit_with(code);
}

void watch(const RemoteOptions& o) {
  RpcClient client(server_address(o.server));
  if (const int code = outcome(follow_job(client, o.id, o.from_seq, o.json))) exit_with(code);
}

void info(const RemoteOptions& o) {
  const json i = RpcClient(server_address(o.server)).call("server.info");
  if (o.json) {
    std::cout << i.dump() << '\n';
  } else {
    std::cout << i.at("name").get<std::string>() << ' ' << i.at("version").get<std::string>()
              << ": " << i.at("workers") << " workers, " << i.at("running") << " running, "
              << i.at("queued") << " queued, " << i.at("connections") << " connections\n";
  }
}

void status(const RemoteOptions& o) {
  print(o, RpcClient(server_address(o.server)).call("job.status", {{"id", o.id}}));
}

// Every page of the listing, newest first.
void list(const RemoteOptions& o) {
  RpcClient client(server_address(o.server));
  json params = json::object();
  if (!o.state.empty()) params["state"] = o.state;
  bool any = false;
  for (;;) {
    const json page = client.call("job.list", params);
    for (const json& job : page.at("jobs")) print(o, job);
    any = any || !page.at("jobs").empty();
    if (page.value("next", json()).is_null()) break;
    params["before"] = page.at("next");
  }
  if (!any && !o.json) {
    std::cout << (o.state.empty() ? "no jobs" : "no " + o.state + " jobs") << '\n';
  }
}

// What the cancel did: cancelled at once, asked a running job to stop, or nothing (it had ended).
void cancel(const RemoteOptions& o) {
  const json params = with_token({{"id", o.id}}, o);
  const json job = RpcClient(server_address(o.server)).call("job.cancel", params);
  if (o.json) {
    std::cout << job.dump() << '\n';
    return;
  }
  const std::string id = job.at("id");
  const std::string state = job.at("state");
  if (!job.at("cancel_requested").get<bool>()) {
    std::cout << id << " had already ended: " << state << '\n';
  } else if (state == "cancelled") {
    std::cout << id << ": cancelled\n";
  } else {
    std::cout << id << ": " << state << ", cancel requested: it stops at its next step\n";
  }
}

void remove(const RemoteOptions& o) {
  const json params = with_token({{"id", o.id}}, o);
  const json r = RpcClient(server_address(o.server)).call("job.delete", params);
  if (o.json) std::cout << r.dump() << '\n';
}

void result(const RemoteOptions& o) {
  const json r = RpcClient(server_address(o.server)).call("job.result", {{"id", o.id}});
  if (o.json) {
    std::cout << r.dump() << '\n';
  } else {
    print_result(std::cout, r);
  }
  if (const int code = outcome(r.at("state"))) exit_with(code);
}

// Fetches the job's trajectory file page by page (job.trajectory) into --out, or into the file's
// own name: into a ".part" file first, renamed into place once whole.
void trajectory(const RemoteOptions& o) {
  RpcClient client(server_address(o.server));
  json page = client.call("job.trajectory", {{"id", o.id}, {"offset", 0}});
  const std::string file = page.at("file").get<std::string>();
  const std::filesystem::path target = o.out_file.empty() ? o.id + "-" + file : o.out_file;
  const std::filesystem::path part = target.string() + ".part";
  std::ofstream out(part, std::ios::binary | std::ios::trunc);
  std::uint64_t written = 0;
  for (;;) {
    const auto data = protocol::base64_decode(page.at("data").get<std::string>());
    if (!data) throw std::runtime_error("job.trajectory answered data that is not base64");
    out.write(data->data(), static_cast<std::streamsize>(data->size()));
    written += data->size();
    // An empty page: the end, or a file cut back meanwhile (a job that went on from a checkpoint).
    if (data->empty() || written >= page.at("size").get<std::uint64_t>()) break;
    page = client.call("job.trajectory", {{"id", o.id}, {"offset", written}});
  }
  out.close();
  if (!out) throw std::runtime_error("cannot write " + part.string());
  std::filesystem::rename(part, target);
  if (o.json) {
    std::cout << json{{"id", o.id}, {"file", target.string()}, {"bytes", written}}.dump() << '\n';
  } else {
    std::cout << o.id << ": " << written << " bytes of " << file << " written to "
              << target.string() << '\n';
  }
}

// A subcommand with the options every remote command shares; `run` does its work.
CLI::App* add(CLI::App& app, const std::string& name, const std::string& help,
              const std::shared_ptr<RemoteOptions>& o, void (*run)(const RemoteOptions&)) {
  CLI::App* cmd = app.add_subcommand(name, help);
  cmd->add_option("--server", o->server, "grainstormd address HOST:PORT (or $GRAINSTORM_SERVER)");
  cmd->add_flag("--json", o->json, "One JSON object per line, for scripts");
  cmd->callback([o, run] {
    try {
      run(*o);
    } catch (const rpc::Error& e) {
      report(e);
    }
  });
  return cmd;
}

void add_token_option(CLI::App* cmd, RemoteOptions& o) {
  cmd->add_option("--token-file", o.token_file,
                  "File with the server's token (or $GRAINSTORM_TOKEN)")
      ->check(CLI::ExistingFile);
}

}  // namespace

void extend_job(const std::string& server, const std::string& token_file, const std::string& id,
                std::int64_t steps, bool as_json) {
  RemoteOptions o;
  o.server = server;
  o.token_file = token_file;
  o.json = as_json;
  try {
    const json params = with_token({{"id", id}, {"steps", steps}}, o);
    print(o, RpcClient(server_address(o.server)).call("job.extend", params));
  } catch (const rpc::Error& e) {
    report(e);
  }
}

void add_remote_commands(CLI::App& app) {
  auto o = std::make_shared<RemoteOptions>();
  CLI::App* sub = add(app, "submit", "Queue a scene on grainstormd; prints the job id", o, submit);
  sub->add_option("scene", o->scene_file, "Scene JSON file")->required()->check(CLI::ExistingFile);
  sub->add_flag("--watch", o->watch,
                "Stream its frames until it ends; exit 0 only if it succeeded");
  sub->add_option("--priority", o->priority, "Higher runs first (default 0)");
  sub->add_option("--id", o->job_id, "Your own job id: submitting it again is a no-op");
  add_token_option(sub, *o);

  CLI::App* w = add(app, "watch",
                    "Stream a job's frames until it ends; exit 0 only if it succeeded", o, watch);
  w->add_option("id", o->id, "Job id")->required();
  w->add_option("--from-seq", o->from_seq, "First frame to show (replayed from the store)");

  add(app, "info", "Ask grainstormd how it is (exit 0 when it answers: a health check)", o, info);
  add(app, "status", "Show a job's state and progress", o, status)
      ->add_option("id", o->id, "Job id")
      ->required();
  add(app, "list", "List jobs, newest first", o, list)
      ->add_option("--state", o->state, "Only jobs in this state")
      ->check(CLI::IsMember({"queued", "running", "succeeded", "failed", "cancelled"}));
  CLI::App* c = add(app, "cancel", "Cancel a queued or running job", o, cancel);
  c->add_option("id", o->id, "Job id")->required();
  add_token_option(c, *o);
  CLI::App* d = add(app, "delete", "Delete a finished job, its frames and summary", o, remove);
  d->add_option("id", o->id, "Job id")->required();
  add_token_option(d, *o);
  add(app, "result", "Print a finished job's summary; exit 0 only if it succeeded", o, result)
      ->add_option("id", o->id, "Job id")
      ->required();
  CLI::App* t = add(app, "trajectory", "Fetch the trajectory file a job writes (output.trajectory)",
                    o, trajectory);
  t->add_option("id", o->id, "Job id")->required();
  t->add_option("--out", o->out_file, "File to write (default: ID-trajectory.gsd or .lammpstrj)");
}

}  // namespace grainstorm::client
