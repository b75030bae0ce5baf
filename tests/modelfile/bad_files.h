// What the model-file tests check of a bad file: the one-line message it gives, and the shape of
// that message (FILE:LINE: key '...', what is wrong, and a fix after ';').
#pragma once

#include <string>

#include <gtest/gtest.h>

#include "hybridgait/core/errors.h"
#include "hybridgait/modelfile/model_file.h"

namespace hybridgait::modelfile {

// The message `text` is refused with (read as "bad.toml"), or "(loaded)" if it loads.
inline std::string ErrorOf(const std::string& text) {
  try {
    ParseModelFile(text, "bad.toml");
  } catch (const InvalidArgument& e) {  // UnknownName too
    return e.what();
  }
  return "(loaded)";
}

// `s` with the first `from` replaced by `to` (a message in place of the file if `from` is absent,
// so that the case fails visibly rather than testing the unchanged base).
inline std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  if (at == std::string::npos) return "(pattern '" + from + "' not in the base file)";
  return s.replace(at, from.size(), to);
}

// One line, starting with `expected` ("bad.toml:LINE: key '...'"), naming `contains`, with a fix.
inline void ExpectOneLineError(const std::string& msg, const std::string& expected,
                               const std::string& contains, const std::string& what) {
  EXPECT_EQ(msg.find('\n'), std::string::npos) << what << ": " << msg;
  EXPECT_EQ(msg.rfind(expected, 0), 0u) << what << ": " << msg;
  EXPECT_NE(msg.find(contains), std::string::npos) << what << ": " << msg;
  EXPECT_NE(msg.find(';'), std::string::npos) << what << " (no fix): " << msg;
}

}  // namespace hybridgait::modelfile
