#pragma once
/// @file export.h
/// Symbol visibility of the plant runtime that plugins link against.

#if defined(__GNUC__)
#define SMC_API __attribute__((visibility("default")))
#else
#define SMC_API
#endif
