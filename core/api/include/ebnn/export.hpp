#pragma once
// EBNN_API marks the classes whose vtable and type_info must live in
// libebnn_api and nowhere else. Plugins are built with hidden visibility;
// without this, each plugin would carry its own hidden copy of, say,
// ebnn::ConfigError's vtable, and an exception thrown by a plugin would point
// into the plugin's memory. Every EBNN_API class also has an out-of-line key
// function (its destructor, defined in core/api/src), so the compiler emits the
// vtable in libebnn_api only.
#define EBNN_API __attribute__((visibility("default")))
