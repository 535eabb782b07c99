// A build without libpqxx: a postgresql:// registry is refused by name.
#include "calib/error.h"
#include "fleet/database.h"

namespace gyrocal::fleet {

std::unique_ptr<Database> OpenPostgres(const std::string&) {
  throw Error("this gyrocal was built without PostgreSQL (libpqxx-dev): use --db sqlite:PATH");
}

}  // namespace gyrocal::fleet
