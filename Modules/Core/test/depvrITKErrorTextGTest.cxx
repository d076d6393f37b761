#include "depvrITKErrorText.h"
#include "itkImage.h"
#include "itkImageFileReader.h"
#include "gtest/gtest.h"

using namespace depvr;

TEST(ITKErrorText, DropsThePrefixAndTheThrowingObjectsAddress)
{
  EXPECT_EQ(ITKErrorText("ITK ERROR: TxtTransformIOTemplate(0x5589821c1b10): Tags must be delimited by :"),
            "Tags must be delimited by :");
  EXPECT_EQ(ITKErrorText("itk::ERROR: MattesMutualInformationImageToImageMetricv4(0x7ffd01): All samples map "
                         "outside moving image buffer."),
            "All samples map outside moving image buffer");
}

TEST(ITKErrorText, DropsAnAddressInsideTheSentenceButKeepsTheWords)
{
  EXPECT_EQ(ITKErrorText("Failed to write: ImageIO(0xABCDEF12) could not open x.nii"),
            "Failed to write: ImageIO could not open x.nii");
  // Not an address: "(0x)" and "(0xZZ)" stay as they are.
  EXPECT_EQ(ITKErrorText("value (0x) and (0xZZ)"), "value (0x) and (0xZZ)");
}

TEST(ITKErrorText, KeepsOnlyTheFirstNonEmptyLine)
{
  EXPECT_EQ(ITKErrorText("\n  \nCould not create IO object for reading file x\n  Tried to create one of:\n  NiftiImageIO\n"),
            "Could not create IO object for reading file x");
  EXPECT_EQ(ITKErrorText("", "cannot be read"), "cannot be read");
  EXPECT_EQ(ITKErrorText("ITK ERROR: Foo(0x1): ...", "fallback"), "fallback");
}

TEST(ITKErrorText, ARealReaderExceptionBecomesOneLineWithoutAddresses)
{
  using ReaderType = itk::ImageFileReader<itk::Image<float, 3>>;
  auto reader = ReaderType::New();
  reader->SetFileName("/nonexistent/depvr/volume.nii");
  try
  {
    reader->Update();
    FAIL() << "reading a missing file did not throw";
  }
  catch (const itk::ExceptionObject & e)
  {
    const std::string raw = e.GetDescription();
    const std::string text = ITKErrorText(e);
    ASSERT_TRUE(raw.find("0x") != std::string::npos || raw.find('\n') != std::string::npos) << raw;
    EXPECT_FALSE(text.empty());
    EXPECT_EQ(text.find("0x"), std::string::npos) << text;
    EXPECT_EQ(text.find('\n'), std::string::npos) << text;
    EXPECT_EQ(text.find("ITK ERROR"), std::string::npos) << text;
  }
}
