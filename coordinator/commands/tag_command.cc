// `dpw-coordinator tag NAME TAG...`: adds tags to a sweep (or removes them with
// --remove); prints the sweep's tags.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "coordinator/commands/commands.h"
#include "coordinator/commands/lifecycle.h"

namespace dpw::cli {
namespace {

struct TagFlags {
  DbFlags db;
  std::vector<std::string> tags;
  bool remove = false;
};

int RunTag(TagFlags& a) {
  for (const auto& t : a.tags)
    if (std::string why = TagProblem(t); !why.empty()) return Fail(why);
  // Listing the tags reads; adding or removing them writes.
  std::unique_ptr<ResultsReader> store;
  if (a.tags.empty()) {
    auto reader = OpenForSweep(&a.db);
    if (!reader.ok()) return Fail(reader.status().message());
    store = std::move(reader).value();
  } else {
    auto writer = OpenToWrite(&a.db);
    if (!writer.ok()) return Fail(writer.status().message());
    Status s = a.remove ? (*writer)->RemoveSweepTags(a.db.sweep, a.tags)
                        : (*writer)->AddSweepTags(a.db.sweep, a.tags);
    if (!s.ok()) return Fail(s.message(), kExitFailedJobs);
    store = std::move(writer).value();
  }
  auto rec = store->GetSweep(a.db.sweep);
  if (!rec.ok() || !*rec) return Fail("cannot read sweep " + a.db.sweep, kExitFailedJobs);
  std::printf("%s: %s\n", a.db.sweep.c_str(),
              (*rec)->tags.empty() ? "(no tags)" : JoinTags((*rec)->tags, " ").c_str());
  return kExitOk;
}

}  // namespace

Command AddTagCommand(CLI::App& app) {
  auto f = std::make_shared<TagFlags>();
  auto* c =
      app.add_subcommand("tag", "Add tags to a sweep (--remove: take them off); prints its tags");
  AddSweepArgument(c, &f->db);
  c->add_option("TAG", f->tags, "tags: 1 to 64 bytes each, no spaces or commas");
  c->add_flag("--remove,-r", f->remove, "remove the tags instead");
  return {c, [f] { return RunTag(*f); }};
}

}  // namespace dpw::cli
