#include "command_runner.hpp"

#include <exception>
#include <iostream>

#include "option_names.hpp"
#include "remote_client.hpp"
#include "wheelset/case/work_estimate.hpp"
#include "wheelset/numerics/numerical_error.hpp"
#include "wheelset/numerics/validation.hpp"

namespace wheelset::cli {

int runCommand(CommandFunction command, const std::vector<std::string>& args) {
  try {
    return command(args);
  } catch (const RemoteError& e) {
    std::cerr << "error: " << e.what() << '\n';
    return e.exitCode();
  } catch (const BudgetError& e) {
    // Over this machine's resources: the request must change, like invalid input.
    std::cerr << "error: " << e.what() << '\n';
    return 2;
  } catch (const ValidationError& e) {
    std::cerr << "error: " << withOptionName(e).what() << '\n';
    return 2;
  } catch (const NumericalError& e) {
    // Valid input, but the model could not solve the case (ConvergenceError too): the message
    // says what failed and where.
    std::cerr << "error: " << e.what() << '\n';
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << e.what() << '\n';
    return 1;
  }
}

}  // namespace wheelset::cli
