#pragma once
// CMocka from C++ (its header has no extern "C" guard).
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
extern "C" {
#include <cmocka.h>
}
