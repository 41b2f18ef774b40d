// The sub-commands of `tpdm`: each adds itself to the application and
// returns what runs it once the command line is parsed. One file each.
#pragma once

#include <functional>

#include "cli.hpp"

namespace tpdm::app {

using Runner = std::function<int()>;

Runner add_compare(CLI::App& app, Context& ctx);       // compare_command.cpp
Runner add_report(CLI::App& app, Context& ctx);        // compare_command.cpp (compare, written as a page)
Runner add_curvature(CLI::App& app, Context& ctx);     // curvature_command.cpp
Runner add_degrade(CLI::App& app, Context& ctx);       // degrade_command.cpp
Runner add_quantization(CLI::App& app, Context& ctx);  // quantization_command.cpp
Runner add_calibrate(CLI::App& app, Context& ctx);     // calibrate_command.cpp
Runner add_batch(CLI::App& app, Context& ctx);         // batch_command.cpp
Runner add_eval(CLI::App& app, Context& ctx);          // eval_command.cpp
Runner add_demo(CLI::App& app, Context& ctx);          // demo_command.cpp
Runner add_render(CLI::App& app, Context& ctx);        // render_command.cpp

}  // namespace tpdm::app
