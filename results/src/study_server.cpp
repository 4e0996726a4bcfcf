#include "sweep/results/study_server.hpp"

#include <ostream>

#ifdef SWEEP_WITH_HTTPLIB

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <regex>
#include <sstream>
#include <thread>

#include "sweep/orchestrator/commands/status_command.hpp"
#include "sweep/orchestrator/store/store.hpp"
#include "sweep/results/results_database.hpp"
#include "sweep/results/study_plot.hpp"

// After Eigen (through store.hpp): httplib brings <resolv.h>, whose _res macro breaks
// Eigen's headers.
#include <httplib.h>

#include "html_escape.hpp"

namespace sweep::results {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string url_part(const std::string& text) {
  std::string out;
  const char* hex = "0123456789ABCDEF";
  for (unsigned char c : text) {
    if (std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == '~') {
      out += static_cast<char>(c);
    } else {
      out += '%';
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  return out;
}

std::string page(const std::string& title, const std::string& body, const std::string& script) {
  return "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>" + html_escaped(title) +
         " - sweep</title><style>body{font-family:sans-serif;margin:1.5em}"
         "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:2px 6px;"
         "font-size:90%}th{background:#eee}pre{background:#f6f6f6;padding:8px}"
         "img{max-width:48%;margin:4px;border:1px solid #ddd}</style></head><body>"
         "<p><a href=\"/\">studies</a> | <a href=\"/runs\">runs</a> | "
         "<a href=\"/api/status\">/api/status</a></p>\n" +
         body + (script.empty() ? "" : "<script>" + script + "</script>") + "</body></html>\n";
}

const char* kStatuses[] = {"done", "running", "pending", "failed", "blocked"};

std::string eta_text(const json& s) {
  if (s["eta_s"].is_null()) return "-";
  const auto d = [](double seconds) {
    std::ostringstream o;
    o.precision(3);
    if (seconds < 120)
      o << seconds << " s";
    else if (seconds < 7200)
      o << seconds / 60 << " min";
    else
      o << seconds / 3600 << " h";
    return o.str();
  };
  std::string text = d(s["eta_s"].get<double>());
  if (s["eta_at_most_s"].get<double>() > s["eta_s"].get<double>())
    text += " (at most " + d(s["eta_at_most_s"].get<double>()) + ")";
  return text;
}

// The counts of one study as table cells whose ids the refresh script fills in again.
std::string count_cells(const json& s, const std::string& key) {
  std::string out;
  for (const char* status : kStatuses)
    out += "<td id=\"" + html_escaped(key) + "-" + status + "\" class=\"count-" + status + "\">" +
           std::to_string(s["runs"][status].get<long>()) + "</td>";
  const std::string total =
      std::to_string(s["registered"].get<long>()) +
      (s["at_most"].is_null() ? "" : " (at most " + s["at_most"].dump() + ")");
  out += "<td id=\"" + html_escaped(key) + "-total\">" + html_escaped(total) + "</td>";
  out += "<td id=\"" + html_escaped(key) + "-eta\">" + html_escaped(eta_text(s)) + "</td>";
  out += "<td id=\"" + html_escaped(key) + "-updated\">" +
         html_escaped(s["updated"].get<std::string>()) + "</td>";
  return out;
}

std::string count_header() {
  std::string out;
  for (const char* status : kStatuses) out += std::string("<th>") + status + "</th>";
  return out + "<th>runs</th><th>ETA</th><th>updated</th>";
}

// Once the page has loaded, fetches /api/status `seconds` after each answer and writes the
// counts into the cells of count_cells(); `on_change` runs when a study's last activity
// moved (e.g. reload figures) and the script expression `ready` is true; while it is false
// the study stays unseen, so a later answer tries again.
std::string refresh_script(double seconds, const std::string& on_change,
                           const std::string& ready = "true") {
  return R"js(
function eta(s){if(s.eta_s===null)return '-';const d=x=>x<120?x.toPrecision(3)+' s':
 x<7200?(x/60).toPrecision(3)+' min':(x/3600).toPrecision(3)+' h';let t=d(s.eta_s);
 if(s.eta_at_most_s>s.eta_s)t+=' (at most '+d(s.eta_at_most_s)+')';return t;}
const seen={};
async function refresh(){try{const r=await fetch('/api/status');const st=await r.json();
 const w=document.getElementById('writer');if(w)w.textContent=st.writer_active?
 'a sweep run is writing now':'no sweep run active';
 for(const s of st.studies){const k=s.name;
  for(const c of ['done','running','pending','failed','blocked']){
   const e=document.getElementById(k+'-'+c);if(e)e.textContent=s.runs[c];}
  const t=document.getElementById(k+'-total');if(t)t.textContent=s.registered+
   (s.at_most===null?'':' (at most '+s.at_most+')');
  const e=document.getElementById(k+'-eta');if(e)e.textContent=eta(s);
  const u=document.getElementById(k+'-updated');if(u)u.textContent=s.updated;
  if(seen[k]!==undefined&&seen[k]!==s.updated){if(!()js" +
         ready + R"js())continue;)js" + on_change + R"js(}
  seen[k]=s.updated;}}catch(e){}}
function loop(){refresh().finally(()=>setTimeout(loop,)js" +
         std::to_string(static_cast<int>(seconds * 1000)) + R"js());}
if(document.readyState==='complete')loop();else window.addEventListener('load',loop);
)js";
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

class StudyServer {
 public:
  StudyServer(const ServeOptions& options, fs::path scratch)
      : options_(options), scratch_(std::move(scratch)) {}

  json status(const std::string& study = "") {
    orchestrator::Store store(options_.db_path, orchestrator::Store::Access::read_only);
    return orchestrator::study_status_json(store, options_.db_path, study);
  }

  std::string index() {
    const json st = status();
    std::string body =
        "<h1>Studies in " + html_escaped(options_.db_path) + "</h1><p id=\"writer\">" +
        (st["writer_active"].get<bool>() ? "a sweep run is writing now" : "no sweep run active") +
        "</p><table><tr><th>study</th><th>kind</th>" + count_header() + "</tr>";
    for (const json& s : st["studies"]) {
      const std::string name = s["name"];
      body += "<tr><td><a href=\"/study/" + url_part(name) + "\">" + html_escaped(name) +
              "</a></td><td>" + html_escaped(s["kind"].get<std::string>()) + "</td>" +
              count_cells(s, name) + "</tr>";
    }
    return page("studies", body + "</table>", refresh_script(options_.refresh_s, ""));
  }

  std::string study(const std::string& name) {
    const json st = status(name);
    if (st["studies"].empty()) return "";
    const json& s = st["studies"][0];
    const ResultsDatabase db(options_.db_path);
    const SqlRows about = db.query("SELECT description, file FROM studies WHERE name = ?1", {name});
    std::string body = "<h1 id=\"study-name\">" + html_escaped(name) + "</h1><p>" +
                       html_escaped(s["kind"].get<std::string>()) + " study";
    if (!about.empty() && !about.text(0, "file").empty())
      body += " from " + html_escaped(about.text(0, "file"));
    if (!about.empty() && !about.text(0, "description").empty())
      body += ": " + html_escaped(about.text(0, "description"));
    body += "</p><p id=\"writer\">" +
            std::string(st["writer_active"].get<bool>() ? "a sweep run is writing now"
                                                        : "no sweep run active") +
            "</p><table><tr>" + count_header() + "</tr><tr>" + count_cells(s, name) +
            "</tr></table><p><a href=\"/runs?study=" + url_part(name) +
            "\">its runs</a></p><h2>Figures</h2><div id=\"figures\">";
    const std::string stamp = s["updated"];
    // The study's figures inline; those of single runs (NAME_<run id prefix>.svg: snapshots,
    // profiles of the runs `sweep plot` picks) as links.
    static const std::regex per_run(".*_[0-9a-f]{8}\\.svg");
    std::string links;
    for (const std::string& figure : figures(name, stamp)) {
      const std::string src =
          "/figure/" + url_part(name) + "/" + url_part(figure) + "?v=" + url_part(stamp);
      if (std::regex_match(figure, per_run))
        links += " <a href=\"" + src + "\">" + html_escaped(figure) + "</a>";
      else
        body += "<img class=\"figure\" data-name=\"" + html_escaped(figure) + "\" src=\"" + src +
                "\" alt=\"" + html_escaped(figure) + "\">";
    }
    body += "</div>" + (links.empty() ? "" : "<p>Figures of single runs:" + links + "</p>");
    // New figures once the last ones have loaded: swapping them while they load would keep
    // a slow server's queue growing and the page from ever finishing its load.
    const std::string loaded = "[...document.querySelectorAll('img.figure')].every(i=>i.complete)";
    const std::string reload =
        "for(const i of document.querySelectorAll('img.figure'))i.src='/figure/'+"
        "encodeURIComponent(k)+'/'+encodeURIComponent(i.dataset.name)+'?v='+"
        "encodeURIComponent(s.updated);";
    return page(name, body, refresh_script(options_.refresh_s, reload, loaded));
  }

  // The run table: ?study=NAME&status=S&COLUMN=VALUE for any parameter column of `runs`.
  std::string runs(const httplib::Request& request) {
    static const std::vector<std::string> kColumns = {
        "study", "status", "direction", "branch", "d",        "m", "kn",      "alpha", "beta",
        "Cv",    "eta",    "h",         "R",      "R_over_d", "N", "density", "dt",    "seed"};
    std::string where = "1";
    std::vector<SqlValue> values;
    std::string filters;
    for (const std::string& column : kColumns) {
      if (!request.has_param(column.c_str())) continue;
      const std::string value = request.get_param_value(column.c_str());
      if (value.empty()) continue;
      filters += " " + column + " = " + value;
      const std::string place = "?" + std::to_string(values.size() + 1);
      if (column == "study")
        where += " AND r.run_id IN (SELECT run_id FROM study_runs WHERE study = " + place + ")";
      else
        where += " AND r." + column + " = " + place;
      char* end = nullptr;
      const double number = std::strtod(value.c_str(), &end);
      if (column != "study" && column != "status" && end && *end == '\0')
        values.emplace_back(number);
      else
        values.emplace_back(value);
    }
    const ResultsDatabase db(options_.db_path);
    const SqlRows rows = db.query(
        "SELECT r.run_id, (SELECT group_concat(study, ' ') FROM study_runs s WHERE s.run_id = "
        "r.run_id) AS studies, r.status, r.direction, r.branch, r.R_over_d, r.Cv, r.beta, "
        "r.density, r.N, r.seed, r.wall_s, r.finished FROM runs r WHERE " +
            where + " ORDER BY r.created, r.run_id LIMIT 5000",
        values);
    std::string body = "<h1>Runs</h1><form method=\"get\" action=\"/runs\">";
    for (const char* column : {"study", "status", "R_over_d", "Cv"})
      body += std::string(column) + " <input name=\"" + column + "\" value=\"" +
              html_escaped(request.has_param(column) ? request.get_param_value(column) : "") +
              "\" size=\"10\"> ";
    body +=
        "<input type=\"submit\" value=\"filter\"></form><p>Filter on any parameter column "
        "in the address: /runs?study=S&amp;status=done&amp;beta=0.01. <span id=\"row-count\">" +
        std::to_string(rows.size()) + " runs</span>" + html_escaped(filters) +
        "</p><table id=\"runs\"><tr>";
    for (const std::string& column : rows.columns())
      body += "<th>" + html_escaped(column) + "</th>";
    body += "</tr>";
    for (std::size_t i = 0; i < rows.size(); ++i) {
      body += "<tr class=\"run-row status-" + html_escaped(rows.text(i, "status")) + "\">";
      for (const std::string& column : rows.columns()) {
        const std::string text = rows.text(i, column);
        if (column == "run_id")
          body += "<td><a href=\"/run/" + url_part(text) + "\">" +
                  html_escaped(text.substr(0, 12)) + "</a></td>";
        else
          body += "<td>" + html_escaped(text) + "</td>";
      }
      body += "</tr>";
    }
    return page("runs", body + "</table>", "");
  }

  std::string run(const std::string& id) {
    const ResultsDatabase db(options_.db_path);
    const SqlRows rows = db.query(
        "SELECT run_id, study, parent_run_id, status, start, engine_version, created, started, "
        "finished, wall_s, threads, steps, sim_time_s, error, config_json FROM runs WHERE "
        "run_id = ?1",
        {id});
    if (rows.empty()) return "";
    std::string body = "<h1>Run <span id=\"run-id\">" + html_escaped(id) + "</span></h1><table>";
    for (const std::string& column : rows.columns()) {
      if (column == "config_json") continue;
      std::string text = html_escaped(rows.text(0, column));
      if (column == "parent_run_id" && !text.empty())
        text = "<a href=\"/run/" + url_part(rows.text(0, column)) + "\">" + text + "</a>";
      body += "<tr><th>" + html_escaped(column) + "</th><td>" + text + "</td></tr>";
    }
    std::string config = rows.text(0, "config_json");
    try {
      config = json::parse(config).dump(2);
    } catch (const std::exception&) {
    }
    body += "</table><h2>Parameters (config_json)</h2><pre id=\"config\">" + html_escaped(config) +
            "</pre><h2>Provenance</h2>";
    const SqlRows prov = db.query("SELECT * FROM run_provenance WHERE run_id = ?1", {id});
    if (prov.empty()) {
      body +=
          "<p id=\"provenance\">none recorded (the run is not done, or from before "
          "provenance was kept)</p>";
    } else {
      body += "<table id=\"provenance\">";
      for (const std::string& column : prov.columns())
        body += "<tr><th>" + html_escaped(column) + "</th><td>" +
                html_escaped(prov.text(0, column)) + "</td></tr>";
      body += "</table>";
    }
    return page("run " + id.substr(0, 12), body, "");
  }

  /// The SVG names drawn for `study` at `stamp` (its last activity), drawing them if the
  /// study moved on since the last drawing.
  std::vector<std::string> figures(const std::string& study, const std::string& stamp) {
    std::lock_guard lock(mutex_);
    Drawn& drawn = drawn_[study];
    const auto now = std::chrono::steady_clock::now();
    if (drawn.folder.empty() || (drawn.stamp != stamp && now - drawn.when > drawn.pause)) {
      const fs::path out = scratch_ / std::to_string(++drawings_);
      PlotOptions plot;
      plot.study = study;
      plot.db_path = options_.db_path;
      plot.out_dir = out.string();
      plot.gnuplot = options_.gnuplot;
      std::ostringstream quiet_out, quiet_err;
      plot_studies(plot, quiet_out, quiet_err);
      std::error_code ignored;
      if (!drawn.folder.empty()) fs::remove_all(fs::path(drawn.folder).parent_path(), ignored);
      drawn.folder = (out / study_folder_name(study)).string();
      drawn.stamp = stamp;
      drawn.names.clear();
      for (const auto& entry : fs::directory_iterator(drawn.folder, ignored))
        if (entry.path().extension() == ".svg")
          drawn.names.push_back(entry.path().filename().string());
      // The loop (or the kind's first figure) first, then by name.
      std::sort(drawn.names.begin(), drawn.names.end(),
                [](const std::string& a, const std::string& b) {
                  const bool la = a.find("loops") != std::string::npos,
                             lb = b.find("loops") != std::string::npos;
                  return la != lb ? la : a < b;
                });
      // The pause counts from the drawing's end and grows with its length, so that the
      // figure requests of one page load, arriving while it draws, are served this drawing
      // rather than each drawing anew (a cascade on a busy machine with many runs).
      drawn.when = std::chrono::steady_clock::now();
      drawn.pause =
          std::max<std::chrono::steady_clock::duration>(kRedrawAfter, 3 * (drawn.when - now));
    }
    return drawn.names;
  }

  /// The SVG of figure `name` of `study`, drawn again if the study moved on; nullopt if
  /// none. Read under the lock: a later drawing removes this one's folder.
  std::optional<std::string> figure_svg(const std::string& study, const std::string& name) {
    const json st = status(study);
    if (st["studies"].empty()) return std::nullopt;
    const std::vector<std::string> names = figures(study, st["studies"][0]["updated"]);
    if (std::find(names.begin(), names.end(), name) == names.end()) return std::nullopt;
    std::lock_guard lock(mutex_);
    return slurp((fs::path(drawn_[study].folder) / name).string());
  }

 private:
  // A study that moves on is drawn again no sooner than this after the last drawing ended,
  // or three times that drawing's length if longer (drawing runs gnuplot for every figure of
  // `sweep plot`, seconds on a busy machine).
  static constexpr std::chrono::seconds kRedrawAfter{10};
  struct Drawn {
    std::chrono::steady_clock::time_point when;   ///< the last drawing's end
    std::chrono::steady_clock::duration pause{};  ///< before the next drawing
    std::string stamp, folder;
    std::vector<std::string> names;
  };
  ServeOptions options_;
  fs::path scratch_;
  std::mutex mutex_;
  std::map<std::string, Drawn> drawn_;
  long drawings_ = 0;
};

void install_routes(httplib::Server& server, StudyServer& studies) {
  const auto html = [](httplib::Response& res, const std::string& body) {
    if (body.empty()) {
      res.status = 404;
      res.set_content("not found\n", "text/plain");
    } else {
      res.set_content(body, "text/html; charset=utf-8");
    }
  };
  server.Get("/", [&, html](const httplib::Request&, httplib::Response& res) {
    html(res, studies.index());
  });
  server.Get(R"(/study/([^/]+))", [&, html](const httplib::Request& req, httplib::Response& res) {
    html(res, studies.study(req.matches[1]));
  });
  server.Get("/runs", [&, html](const httplib::Request& req, httplib::Response& res) {
    html(res, studies.runs(req));
  });
  server.Get(R"(/run/([0-9a-f]+))", [&, html](const httplib::Request& req, httplib::Response& res) {
    html(res, studies.run(req.matches[1]));
  });
  server.Get("/api/status", [&](const httplib::Request& req, httplib::Response& res) {
    const json st = studies.status(req.has_param("study") ? req.get_param_value("study") : "");
    res.set_header("Cache-Control", "no-store");
    res.set_content(st.dump(2), "application/json");
  });
  server.Get(R"(/figure/([^/]+)/([A-Za-z0-9._-]+\.svg))", [&](const httplib::Request& req,
                                                              httplib::Response& res) {
    const std::optional<std::string> svg = studies.figure_svg(req.matches[1], req.matches[2]);
    if (!svg) {
      res.status = 404;
      res.set_content("no such figure\n", "text/plain");
      return;
    }
    res.set_header("Cache-Control", "no-store");
    res.set_content(*svg, "image/svg+xml");
  });
  server.set_exception_handler(
      [](const httplib::Request&, httplib::Response& res, std::exception_ptr error) {
        std::string what = "unknown error";
        try {
          std::rethrow_exception(error);
        } catch (const std::exception& e) {
          what = e.what();
        } catch (...) {
        }
        res.status = 500;
        res.set_content("error: " + what + "\n", "text/plain");
      });
}

}  // namespace

int serve_studies(const ServeOptions& options, std::ostream& out, std::ostream& err) {
  try {
    orchestrator::check_database_path(options.db_path);
    orchestrator::Store probe(options.db_path, orchestrator::Store::Access::read_only);
  } catch (const orchestrator::StoreError& error) {
    err << "error: " << error.what() << "\n";
    return 2;
  }
  const fs::path scratch =
      fs::temp_directory_path() / ("sweep-serve-" + std::to_string(::getpid()));
  fs::create_directories(scratch);
  StudyServer studies(options, scratch);
  httplib::Server server;
  install_routes(server, studies);

  // SIGINT/SIGTERM end the server: blocked here (the server's threads inherit the mask), a
  // watcher thread waits for them and stops the server.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  int port = options.port;
  const bool bound = port == 0 ? (port = server.bind_to_any_port(options.host)) > 0
                               : server.bind_to_port(options.host, port);
  int code = 0;
  if (!bound) {
    err << "error: cannot listen on " << options.host << ":" << options.port << "\n";
    code = 2;
  } else {
    std::thread watcher([&server, stop_signals] {
      int signal = 0;
      sigwait(&stop_signals, &signal);
      server.stop();
    });
    out << "serving http://" << options.host << ":" << port << "/ (database " << options.db_path
        << ", read-only; Ctrl-C stops)" << std::endl;
    if (!server.listen_after_bind()) code = 2;
    // After a signal the watcher has ended; after a socket error it waits on: left behind,
    // the process ends anyway.
    if (code == 0)
      watcher.join();
    else
      watcher.detach();
  }
  std::error_code ignored;
  fs::remove_all(scratch, ignored);
  return code;
}

}  // namespace sweep::results

#else  // built without cpp-httplib

namespace sweep::results {

int serve_studies(const ServeOptions&, std::ostream&, std::ostream& err) {
  err << "error: this sweep was built without cpp-httplib (Debian libcpp-httplib-dev): "
         "install it and build again for `sweep serve`\n";
  return 2;
}

}  // namespace sweep::results

#endif
