// pmjtrace: progressive sample sequences and the experiments that compare them.
#include <cstdio>
#include <exception>

#include "cli/commands.h"
#include "cli/options.h"

int main(int argc, char** argv) {
  CLI::App app{"pmjtrace: a path tracer driven by progressive sample sequences"};
  pmj::add_all_commands(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 prints the message (or the help) and gives its own codes, 105 and up: every
    // error of the command line is 2, as any other error.
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const pmj::ExitStatus& e) {
    return e.status;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pmjtrace: error: %s\n", e.what());
    return 2;  // 1 is `check`'s "the images differ", as diff has it
  }
  return 0;
}
