/* FMI 2.0 logger callback for the Rust master.
 *
 * fmi2CallbackLogger is variadic: `message` is a printf format and the arguments follow.
 * Stable Rust cannot define a variadic extern "C" function, so this shim formats the message
 * with vsnprintf and hands the finished string to Rust (sahc_master_log_sink), together with
 * the componentEnvironment pointer that identifies the instance's log buffer.
 * Declaring the callback in Rust with one fixed extra `const char*` argument would only be
 * correct for FMUs that log with the "%s" pattern; third-party FMUs pass real formats
 * ("%g", "%d", several arguments), which that trick would read as garbage. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

extern void sahc_master_log_sink(void *env, const char *instance, int status,
                                 const char *category, const char *message);

void sahc_master_fmi2_logger(void *env, const char *instance, int status,
                             const char *category, const char *message, ...) {
    char small[512];
    va_list args;
    if (message == NULL) {
        sahc_master_log_sink(env, instance, status, category, "(null message)");
        return;
    }
    va_start(args, message);
    int n = vsnprintf(small, sizeof small, message, args);
    va_end(args);
    if (n < 0) {
        sahc_master_log_sink(env, instance, status, category, message);
        return;
    }
    if ((size_t)n < sizeof small) {
        sahc_master_log_sink(env, instance, status, category, small);
        return;
    }
    char *big = malloc((size_t)n + 1);
    if (big == NULL) {
        sahc_master_log_sink(env, instance, status, category, small);
        return;
    }
    va_start(args, message);
    vsnprintf(big, (size_t)n + 1, message, args);
    va_end(args);
    sahc_master_log_sink(env, instance, status, category, big);
    free(big);
}
