#include "grammar/deep_stack.hpp"

#include <pthread.h>

#include <cstring>
#include <exception>
#include <stdexcept>
#include <string>

namespace passplan::grammar {

namespace {

struct Job {
    const std::function<void()>* work;
    std::exception_ptr failure;
};

void* run_job(void* argument) {
    Job* job = static_cast<Job*>(argument);
    try {
        (*job->work)();
    } catch (...) {
        job->failure = std::current_exception();
    }
    return nullptr;
}

void check(int status, const char* what) {
    if (status != 0) throw std::runtime_error(std::string(what) + ": " + std::strerror(status));
}

} // namespace

void run_on_deep_stack(const std::function<void()>& work) {
    pthread_attr_t attributes;
    check(pthread_attr_init(&attributes), "pthread_attr_init");
    Job job{&work, nullptr};
    pthread_t thread{}; // clang -Wsometimes-uninitialized does not see that check() throws first
    int status = pthread_attr_setstacksize(&attributes, deep_stack_bytes);
    if (status == 0) status = pthread_create(&thread, &attributes, run_job, &job);
    pthread_attr_destroy(&attributes);
    check(status, "cannot start the parser thread");
    check(pthread_join(thread, nullptr), "pthread_join");
    if (job.failure) std::rethrow_exception(job.failure);
}

} // namespace passplan::grammar
