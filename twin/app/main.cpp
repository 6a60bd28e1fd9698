#include "twin/app/cli.h"

int main(int argc, char** argv) { return twin::app::runTwin(argc, argv); }
