#include "remora_campaign/process_identity.hpp"
#include "remora_campaign/store.hpp"

#include <optional>
#include <stdexcept>
#include <unistd.h>

namespace remora::campaign {

namespace {

struct Holder {
    long long pid;
    std::optional<long long> start;
    std::string host;
    std::string campaign;
    std::string since;
};

std::optional<Holder> current_holder(sqlite::Database& database) {
    auto statement =
        database.prepare("SELECT pid, pid_start_ticks, host, campaign, since FROM manager_lock");
    if (!statement.step()) return std::nullopt;
    std::optional<long long> start;
    if (!statement.column_is_null(1)) start = statement.column_integer(1);
    return Holder{statement.column_integer(0), start, statement.column_text(2),
                  statement.column_text(3), statement.column_text(4)};
}

[[noreturn]] void refuse(const sqlite::Database& database, const Holder& holder, bool same_host) {
    std::string message = "database " + database.file().string() +
                          " is in use by campaign manager pid " + std::to_string(holder.pid) +
                          " on host " + holder.host + " since " + holder.since + " (campaign " +
                          holder.campaign + ")";
    if (!same_host)
        message += "; from here it cannot be told whether that manager still runs: if it does "
                   "not, remove its lock with: sqlite3 " +
                   database.file().string() + " 'DELETE FROM manager_lock'";
    throw std::runtime_error(message);
}

} // namespace

ManagerLock::ManagerLock(Store& store, const std::string& campaign)
    : store_(store), pid_(getpid()), host_(host_name()) {
    sqlite::Database& database = store_.database_;
    sqlite::Transaction transaction(database);
    if (const auto holder = current_holder(database)) {
        const bool same_host = holder->host == host_;
        if (!same_host || process_alive(holder->pid, holder->start))
            refuse(database, *holder, same_host);
    }
    database
        .prepare(
            "INSERT OR REPLACE INTO manager_lock (id, pid, pid_start_ticks, host, campaign, since) "
            "VALUES (1, ?1, ?2, ?3, ?4, strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))")
        .bind_all(pid_, process_start_ticks(pid_), host_, campaign)
        .run();
    transaction.commit();
}

ManagerLock::~ManagerLock() {
    // Only our own row: another manager may have taken over a lock it believed dead.
    try {
        store_.database_.prepare("DELETE FROM manager_lock WHERE pid = ?1 AND host = ?2")
            .bind_all(pid_, host_)
            .run();
    } catch (const std::exception&) {
        // A lock left behind is taken over by the next manager, since this pid will be gone.
    }
}

} // namespace remora::campaign
