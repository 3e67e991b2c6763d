// `dpw-coordinator note NAME [TEXT]`: sets (or with --append extends) a sweep's note;
// without TEXT prints it.
#include <cstdio>
#include <memory>
#include <string>

#include "coordinator/commands/commands.h"

namespace dpw::cli {
namespace {

// The longest note kept, in bytes.
constexpr size_t kMaxNoteBytes = 4096;

struct NoteFlags {
  DbFlags db;
  std::string text;
  bool given = false;  // TEXT was given (maybe "")
  bool append = false;
};

int RunNote(NoteFlags& a) {
  if (!a.given) {
    auto store = OpenForSweep(&a.db);
    if (!store.ok()) return Fail(store.status().message());
    auto rec = (*store)->GetSweep(a.db.sweep);
    if (!rec.ok() || !*rec) return Fail("cannot read sweep " + a.db.sweep, kExitFailedJobs);
    if (!(*rec)->note.empty()) std::printf("%s\n", (*rec)->note.c_str());
    return kExitOk;
  }
  auto store = OpenToWrite(&a.db);
  if (!store.ok()) return Fail(store.status().message());
  std::string note = a.text;
  if (a.append) {
    auto rec = (*store)->GetSweep(a.db.sweep);
    if (!rec.ok() || !*rec) return Fail("cannot read sweep " + a.db.sweep, kExitFailedJobs);
    if (!(*rec)->note.empty()) note = (*rec)->note + (note.empty() ? "" : "\n" + note);
  }
  if (note.size() > kMaxNoteBytes)
    return Fail("note: " + std::to_string(note.size()) + " bytes; at most " +
                std::to_string(kMaxNoteBytes));
  if (Status s = (*store)->SetSweepNote(a.db.sweep, note); !s.ok())
    return Fail(s.message(), kExitFailedJobs);
  return kExitOk;
}

}  // namespace

Command AddNoteCommand(CLI::App& app) {
  auto f = std::make_shared<NoteFlags>();
  auto* c = app.add_subcommand("note",
                               "Set a sweep's note (shown by list, show and status); without "
                               "TEXT print it, with \"\" clear it");
  AddSweepArgument(c, &f->db);
  CLI::Option* text = c->add_option("TEXT", f->text, "the note");
  c->add_flag("--append,-a", f->append, "add TEXT as a new line of the note instead");
  return {c, [f, text] {
            f->given = text->count() > 0;
            return RunNote(*f);
          }};
}

}  // namespace dpw::cli
