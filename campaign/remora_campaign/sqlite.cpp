#include "remora_campaign/sqlite.hpp"

#include "remora_campaign/storage.hpp"

#include <stdexcept>

namespace remora::campaign::sqlite {

namespace {

// code: the SQLite result code, when the failure has one. SQLite names what failed ("attempt to
// write a readonly database", "disk I/O error") but not why the file system refused it.
std::string describe(const std::filesystem::path& file, std::string_view reason,
                     std::string_view sql, int code = SQLITE_OK) {
    std::string message = "SQLite error in " + file.string() + ": " + std::string(reason);
    if (!sql.empty()) message += " (SQL: " + std::string(sql) + ")";
    const int primary = code & 0xff;
    if (primary == SQLITE_READONLY || primary == SQLITE_FULL || primary == SQLITE_IOERR ||
        primary == SQLITE_CANTOPEN)
        if (const auto problem = storage_problem(file.has_parent_path() ? file.parent_path() : "."))
            message += "; " + *problem;
    return message;
}

} // namespace

Database::Database(const std::filesystem::path& file, int flags) : file_(file) {
    sqlite3* connection = nullptr;
    const int code = sqlite3_open_v2(file.c_str(), &connection, flags, nullptr);
    // sqlite3_open_v2 hands back a handle even on failure; it must still be closed.
    connection_.reset(connection);
    if (code != SQLITE_OK) {
        const std::string reason = connection ? sqlite3_errmsg(connection) : sqlite3_errstr(code);
        throw std::runtime_error(describe(file, "cannot open: " + reason, "", code));
    }
    sqlite3_extended_result_codes(connection, 1);
}

void Database::execute(std::string_view sql) {
    const std::string text(sql);
    char* error = nullptr;
    const int code = sqlite3_exec(handle(), text.c_str(), nullptr, nullptr, &error);
    if (code == SQLITE_OK) return;
    const std::string reason = error ? error : sqlite3_errmsg(handle());
    sqlite3_free(error);
    throw std::runtime_error(describe(file_, reason, sql, sqlite3_extended_errcode(handle())));
}

Statement Database::prepare(std::string_view sql) {
    return Statement(*this, sql);
}

long long Database::changes() const {
    return sqlite3_changes64(handle());
}

void Database::fail(std::string_view sql) const {
    throw std::runtime_error(
        describe(file_, sqlite3_errmsg(handle()), sql, sqlite3_extended_errcode(handle())));
}

Statement::Statement(Database& database, std::string_view sql) : database_(&database), sql_(sql) {
    sqlite3_stmt* statement = nullptr;
    const char* tail = nullptr;
    if (sqlite3_prepare_v2(database.handle(), sql_.data(), static_cast<int>(sql_.size()),
                           &statement, &tail) != SQLITE_OK)
        database.fail(sql_);
    statement_.reset(statement);
    // A second statement after the first would be silently ignored by sqlite3_prepare_v2.
    const std::string_view rest(tail, sql_.data() + sql_.size() - tail);
    if (rest.find_first_not_of(" \t\r\n;") != std::string_view::npos)
        throw std::runtime_error(
            describe(database.file(), "only one statement may be given at a time", sql_));
    if (!statement_)
        throw std::runtime_error(describe(database.file(), "no statement given", sql_));
}

void Statement::check_bind(int code) {
    if (code != SQLITE_OK) database_->fail(sql_);
}

void Statement::bind_null(int index) {
    check_bind(sqlite3_bind_null(statement_.get(), index));
}

void Statement::bind_integer(int index, long long value) {
    check_bind(sqlite3_bind_int64(statement_.get(), index, value));
}

void Statement::bind_real(int index, double value) {
    check_bind(sqlite3_bind_double(statement_.get(), index, value));
}

void Statement::bind_text(int index, std::string_view value) {
    check_bind(sqlite3_bind_text64(statement_.get(), index, value.data(), value.size(),
                                   SQLITE_TRANSIENT, SQLITE_UTF8));
}

bool Statement::step() {
    const int code = sqlite3_step(statement_.get());
    if (code == SQLITE_ROW) return true;
    if (code == SQLITE_DONE) return false;
    database_->fail(sql_);
}

void Statement::run() {
    if (step()) throw std::runtime_error(describe(database_->file(), "unexpected row", sql_));
}

void Statement::reset() {
    sqlite3_reset(statement_.get());
    sqlite3_clear_bindings(statement_.get());
}

int Statement::column_count() const {
    return sqlite3_column_count(statement_.get());
}

std::string Statement::column_name(int column) const {
    return sqlite3_column_name(statement_.get(), column);
}

int Statement::column_type(int column) const {
    return sqlite3_column_type(statement_.get(), column);
}

bool Statement::column_is_null(int column) const {
    return column_type(column) == SQLITE_NULL;
}

long long Statement::column_integer(int column) const {
    return sqlite3_column_int64(statement_.get(), column);
}

double Statement::column_real(int column) const {
    return sqlite3_column_double(statement_.get(), column);
}

std::string Statement::column_text(int column) const {
    const auto* text = sqlite3_column_text(statement_.get(), column);
    const int bytes = sqlite3_column_bytes(statement_.get(), column);
    return text ? std::string(reinterpret_cast<const char*>(text), bytes) : std::string();
}

std::optional<std::string> Statement::column_optional_text(int column) const {
    if (column_is_null(column)) return std::nullopt;
    return column_text(column);
}

std::optional<double> Statement::column_optional_real(int column) const {
    if (column_is_null(column)) return std::nullopt;
    return column_real(column);
}

Transaction::Transaction(Database& database) : database_(database) {
    database_.execute("BEGIN IMMEDIATE");
}

Transaction::~Transaction() {
    // Nothing to report from a destructor: a failed ROLLBACK leaves SQLite to roll back
    // when the connection closes, which is the same outcome.
    if (open_) sqlite3_exec(database_.handle(), "ROLLBACK", nullptr, nullptr, nullptr);
}

void Transaction::commit() {
    database_.execute("COMMIT");
    open_ = false;
}

} // namespace remora::campaign::sqlite
