// ratchet-snapshot: `ratchet snapshot` as a program of its own, for the image
// tests and for use before the subcommand is wired into the ratchet CLI.
#include "snapshot_cmd.h"

int main(int argc, char** argv) { return ratchet::snapshot_main(argc, argv); }
