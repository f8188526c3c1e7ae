// The shadecheck command's pieces (cli/src): each subcommand adds its options to the app and
// returns what runs it once parsed; main.cpp only dispatches.
#pragma once

#include <functional>
#include <iostream>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "shadecheck/errors.h"

namespace shadecheck::cli {

// Runs a subcommand's body; bad input and an unusable environment end it with their message and
// exit code 2 (never an uncaught exception).
template <class Body>
int guarded(Body&& body) {
  try {
    return body();
  } catch (const shadecheck::InputError& e) {
    std::cerr << "shadecheck: " << e.what() << "\n";
  } catch (const shadecheck::EnvironmentError& e) {
    std::cerr << "shadecheck: " << e.what() << "\n";
  } catch (const std::exception& e) {
    std::cerr << "shadecheck: " << e.what() << "\n";
  }
  return 2;
}

// A subcommand: its CLI11 app, and what runs it once parsed (the exit code)
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

Command add_run(CLI::App& app);      // run_command.cpp
Command add_cases(CLI::App& app);    // small_commands.cpp
Command add_bench(CLI::App& app);    // small_commands.cpp
Command add_grade(CLI::App& app);    // grade_command.cpp
Command add_merge(CLI::App& app);    // small_commands.cpp
Command add_history(CLI::App& app);  // history_command.cpp
Command add_diff(CLI::App& app);     // diff_command.cpp
Command add_check(CLI::App& app);    // check_command.cpp

}  // namespace shadecheck::cli
